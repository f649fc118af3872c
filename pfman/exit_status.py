"""Exit statuses of the pfman command line (pfman.cli and its subcommand modules)."""
EXIT_OK = 0          # nothing wrong
EXIT_ERRORS = 1      # the input has errors (diagnostics printed)
EXIT_USAGE = 2       # bad command line or unreadable file
