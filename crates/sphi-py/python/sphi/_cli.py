"""The ``sphi`` console command installed by pip: the same CLI as the Rust binary."""

import sys


def main() -> int:
    from ._sphi import cli

    code = cli(["sphi", *sys.argv[1:]])
    sys.exit(code)


if __name__ == "__main__":
    main()
