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
      - name: the Python wheel (abi3, Python >= 3.9)
        run: .venv/bin/maturin build --release --manifest-path crates/fif-py/Cargo.toml --out dist
      - uses: actions/upload-artifact@v4
        with:
          name: fif-python-wheel
          path: dist/*.whl
      - uses: actions/upload-artifact@v4
        with:
          name: figures-and-results
          path: |
            out/quick/
            figures/
            results/
