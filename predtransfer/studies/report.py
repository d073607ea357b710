"""``python -m predtransfer.studies.report FOLDER``: a stored study's verdicts, figures and
report, redrawn from its record and stored runs only (nothing runs). ``--index ROOT``: the
index of every study stored under ROOT, ROOT/EXPERIMENTS.md (make experiments' last step)."""
import argparse
import sys

from ..errors import InputError, exit_status
from ..run import store
from . import common, write_report


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m predtransfer.studies.report",
                                 description="Redraw a stored study's report, verdicts and "
                                             "figures without running anything.")
    ap.add_argument("folder", nargs="?",
                    help="the study's folder, e.g. work/experiments/readings")
    ap.add_argument("--index", metavar="ROOT",
                    help="instead: write ROOT/EXPERIMENTS.md, the index of the studies under ROOT")
    args = ap.parse_args(argv)

    def body():
        if args.index is not None:
            store.check_results_dir(args.index, "--index")
            with store.locked(args.index, "index"):
                print(f"index -> {common.write_index(args.index)}")
            return
        if args.folder is None:
            raise InputError("folder", "give a study's folder (or --index ROOT)")
        store.check_results_dir(args.folder, "study folder")
        common.load_record(args.folder)  # not a study: refused before the lock is made
        with store.locked(args.folder, "report"):
            write_report(args.folder)

    return exit_status("predtransfer.studies.report", body)


if __name__ == "__main__":
    sys.exit(main())
