# The start of every job of reproduce.yml after `build`: Python and the COLMAP bridge's venv, the
# binaries `build` made, and the outputs of the phase before (results, figures, the COLMAP model).
name: prepare
description: venv, the built binaries and the previous phase's outputs
inputs:
  outputs:
    description: "the artifact of the phase before (outputs-<phase>), or empty"
    required: false
    default: ""
runs:
  using: composite
  steps:
    - uses: actions/setup-python@v5
      with:
        python-version: "3.11"
    - name: the COLMAP bridge's venv (pycolmap)
      shell: bash
      run: bash tools/setup-venv.sh
    - uses: actions/download-artifact@v4
      with:
        name: bins
        path: bins
    - name: the binaries into target/release
      shell: bash
      run: mkdir -p target/release && tar -xf bins/bins.tar -C target/release
    - if: inputs.outputs != ''
      uses: actions/download-artifact@v4
      with:
        name: ${{ inputs.outputs }}
        path: previous
    - if: inputs.outputs != ''
      name: the previous phase's outputs over the checkout
      shell: bash
      run: tar -xf previous/outputs.tar
