#!/usr/bin/env python3
"""Executes a notebook end to end with nbclient (Debian python3-nbclient, python3-ipykernel), as
CI does: any cell that raises fails the run (exit 1). Usage: run_notebook.py NOTEBOOK [OUT.ipynb]
writes the executed copy to OUT.ipynb when given. Exit 77 (a skip for ctest) when nbclient,
ipykernel, pandas or matplotlib is not installed."""

import sys

try:
    import ipykernel  # noqa: F401  (the kernel nbclient starts)
    import matplotlib
    import nbclient
    import nbformat
    import pandas  # noqa: F401
except ImportError as e:
    print(f"skipped: {e.name} is not installed (apt-get install python3-nbclient "
          "python3-ipykernel python3-pandas python3-matplotlib)")
    sys.exit(77)

matplotlib.use("Agg")


def main(argv):
    if len(argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        return 2
    nb = nbformat.read(argv[1], as_version=4)
    client = nbclient.NotebookClient(nb, timeout=900, kernel_name="python3",
                                     resources={"metadata": {"path": "."}})
    try:
        client.execute()
    except nbclient.exceptions.CellExecutionError as e:
        print(e, file=sys.stderr)
        return 1
    if len(argv) == 3:
        nbformat.write(nb, argv[2])
    print(f"{argv[1]}: {len(nb.cells)} cells ran without error")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
