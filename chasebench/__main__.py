"""``python -m chasebench``: the console command."""

from chasebench.console import main

if __name__ == "__main__":
    raise SystemExit(main())
