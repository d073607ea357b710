"""Environment families. Each compiles a task into a TabularEnv or steps it itself."""
