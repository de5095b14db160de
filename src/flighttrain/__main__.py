"""The `flighttrain` command's entry point (`python -m flighttrain` too).

It imports the command line inside a guard: a Ctrl-C while the numeric libraries load
ends the command with one line and exit code 130, not a traceback.
"""

import sys


def main() -> int:
    """Run the command line (flighttrain.cli.main); Ctrl-C at start-up exits 130."""
    try:
        from flighttrain.cli import main as cli_main

        return cli_main()
    except KeyboardInterrupt:
        print("flighttrain: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
