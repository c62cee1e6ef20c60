"""python3 -m gearsim.plot FOLDER... [--out DIR] [--report]"""

import sys

from . import main

sys.exit(main())
