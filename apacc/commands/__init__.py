"""`apacc` subcommands, one module each (see apacc.cli)."""
