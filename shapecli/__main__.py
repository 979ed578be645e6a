from shapecli.cli.main import main

main()
