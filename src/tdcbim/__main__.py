import sys

from tdcbim.cli import main

sys.exit(main())
