from freeform.cli import main

raise SystemExit(main())
