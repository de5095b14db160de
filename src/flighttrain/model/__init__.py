"""State layout, model compilation, force assembly and Jacobian."""
