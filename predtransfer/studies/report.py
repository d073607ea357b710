"""``python -m predtransfer.studies.report FOLDER``: a stored study's verdicts, figures and
report, redrawn from its record and stored runs only (nothing runs)."""
import argparse
import sys

from ..errors import exit_status
from ..run import store
from . import report


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m predtransfer.studies.report",
                                 description="Redraw a stored study's report, verdicts and "
                                             "figures without running anything.")
    ap.add_argument("folder", help="the study's folder, e.g. work/experiments/readings")
    args = ap.parse_args(argv)

    def body():
        store.check_results_dir(args.folder, "study folder")
        with store.locked(args.folder, "report"):
            report(args.folder)

    return exit_status("predtransfer.studies.report", body)


if __name__ == "__main__":
    sys.exit(main())
