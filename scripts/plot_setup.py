"""What the plot scripts start with: matplotlib's pyplot on the file-only Agg backend, or exit
code 3 (the scripts' "matplotlib not importable") with the script's name and the import error."""
import sys


def pyplot(script):
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - depends on the installation
        sys.stderr.write("%s: matplotlib not importable: %s\n" % (script, exc))
        sys.exit(3)
    return plt
