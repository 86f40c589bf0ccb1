tree: Align
﻿skills: {}
