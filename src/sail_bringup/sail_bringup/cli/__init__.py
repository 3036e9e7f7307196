"""The ``sailbot`` command line. One module per subcommand; see :mod:`sail_bringup.cli.main`."""
