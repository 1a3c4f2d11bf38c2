"""python -m train <command> [args]: dispatch to the pronk training tools.

Minimal dispatcher created by the exporter's owner; the training owner adds subcommands to
COMMANDS (name -> "module:function", the function takes argv without the subcommand and
returns an exit code)."""
import importlib
import sys

COMMANDS = {
    "export": "train.export:main_export",   # weights -> policy/<name>/ (ONNX + generated C)
}


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help") or argv[0] not in COMMANDS:
        print("usage: python -m train {%s} [args]" % ",".join(sorted(COMMANDS)), file=sys.stderr)
        return 0 if argv and argv[0] in ("-h", "--help") else 2
    mod, fn = COMMANDS[argv[0]].split(":")
    return int(getattr(importlib.import_module(mod), fn)(argv[1:]) or 0)


if __name__ == "__main__":
    sys.exit(main())
