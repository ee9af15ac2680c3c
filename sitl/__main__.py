import sys

from sitl.app.cli import main

sys.exit(main())
