"""``python -m wheelrail._build_kernels``: compile the kernels ahead of time (``make install`` runs it; see
:mod:`wheelrail._aot`). Never fails: without a compiler it says so and the JIT kernels are used."""

from wheelrail._aot import main

if __name__ == "__main__":
    raise SystemExit(main())
