from freeform.cli.main import main

raise SystemExit(main())
