from shapecli.cli import main

main()
