"""Entry point of the bundled app (PyInstaller runs this file as ``__main__``)."""

import multiprocessing
import sys

from app.cli import main

if __name__ == "__main__":
    # a CSG of big inputs is evaluated in a spawned worker process (app/csg_jobs.py): in the
    # bundle that process is this executable again, which must run the worker, not the app
    multiprocessing.freeze_support()
    sys.exit(main())
