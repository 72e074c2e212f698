name: ci
on: [push, pull_request]
jobs:
  test:
    runs-on: ubuntu-latest
    timeout-minutes: 60
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
        with:
          components: rustfmt, clippy
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: tests, default job, quick experiments
        run: bash .ci/run
        env:
          CARGO_TARGET_DIR: ${{ github.workspace }}/target
      - uses: actions/upload-artifact@v4
        with:
          name: figures-and-results
          path: |
            out/quick/
            figures/
            results/
  wheel:
    # The Python package as a manylinux abi3 wheel (one wheel for CPython >= 3.9), built in
    # maturin's manylinux container, then installed into a fresh venv and imported, timed.
    runs-on: ubuntu-latest
    timeout-minutes: 40
    steps:
      - uses: actions/checkout@v4
      - uses: PyO3/maturin-action@v1
        with:
          working-directory: crates/fif-py
          manylinux: auto
          args: --release --out dist
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: install the wheel into a fresh venv (timed) and query a field
        run: |
          python -m venv /tmp/wheel-venv
          start=$(date +%s)
          /tmp/wheel-venv/bin/pip install --quiet crates/fif-py/dist/*.whl
          echo "wheel install took $(( $(date +%s) - start )) s"
          /tmp/wheel-venv/bin/python -c "import numpy as np, fif; f = fif.Field.build(np.random.default_rng(0).uniform(-5, 5, (200, 3)), 'quad:0.5', (-1, -1, -1), (1, 1, 1), 0.5); print(fif.__version__, f, f.metric_at([0, 0, 0, 1.0, 0, 0, 0]))"
      - uses: actions/upload-artifact@v4
        with:
          name: fif-python-wheel
          path: crates/fif-py/dist/*.whl
