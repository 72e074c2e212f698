# The whole pipeline (`just reproduce`) on GitHub's runners, started by hand (Actions >
# reproduce > Run workflow): the phases of tools/shards.sh in order. `simulate` and `map` (the
# timed stages) run whole, one after the other; `plan`, `localize` and `analyse` run as a matrix of shards, each
# uploading its folder (checksummed per-case markers with commit and revision, and the planners'
# run folders) as an artifact, then one merge job that downloads them, refuses the merge unless
# every case is in exactly one shard and was computed by this commit's code, writes the tables
# and figures, and uploads the outputs the next phase reads. The last job uploads the results
# page, the tables and the figures. Wall times to expect: README.md ("Running it on a batch
# engine"). tools/check_workflows.py checks this file in CI; `bash tools/ci_shards_check.sh`
# runs the same shard and merge steps on the quick pipeline.
name: reproduce
on:
  workflow_dispatch:
    inputs:
      shards:
        description: "shards per shardable phase (plan, localize, analyse), 1-16"
        required: true
        default: "4"
      quick:
        description: "the CI-sized pipeline (minutes) instead of the full one (hours)"
        type: boolean
        default: false

env:
  CARGO_TERM_COLOR: never
  # `--quick` or nothing, before the command of every tools/shards.sh call.
  QUICK: ${{ inputs.quick && '--quick' || '' }}

jobs:
  build:
    runs-on: ubuntu-latest
    timeout-minutes: 60
    outputs:
      shards: ${{ steps.matrix.outputs.shards }}
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: the COLMAP bridge's venv (pycolmap)
        run: bash tools/setup-venv.sh
      - name: build
        run: cargo build --release --locked --workspace --bins
      - name: the binaries as one archive (artifacts do not keep the executable bit)
        run: find target/release -maxdepth 1 -type f -executable -printf '%P\n' | tar -cf bins.tar -C target/release -T -
      - uses: actions/upload-artifact@v4
        with:
          name: bins
          path: bins.tar
          retention-days: 5
      - id: matrix
        name: the shard list
        env:
          SHARDS: ${{ inputs.shards }}
        run: |
          case "$SHARDS" in ''|*[!0-9]*) echo "shards: '$SHARDS' is not a number"; exit 1 ;; esac
          if [ "$SHARDS" -lt 1 ] || [ "$SHARDS" -gt 16 ]; then echo "shards: $SHARDS is not in 1-16"; exit 1; fi
          echo "shards=$(seq -s, 1 "$SHARDS" | sed 's/^/[/; s/$/]/')" >> "$GITHUB_OUTPUT"

  simulate:
    needs: build
    runs-on: ubuntu-latest
    timeout-minutes: 120
    steps:
      - uses: actions/checkout@v4
      - uses: ./.github/actions/prepare
      - run: tools/shards.sh $QUICK whole simulate
      - run: tar -cf outputs.tar $(tools/shards.sh $QUICK outputs)
      - uses: actions/upload-artifact@v4
        with:
          name: outputs-simulate
          path: outputs.tar
          retention-days: 5

  map:
    # After simulate, so that every phase's outputs carry the ones before them (one archive).
    needs: [build, simulate]
    runs-on: ubuntu-latest
    timeout-minutes: 120
    steps:
      - uses: actions/checkout@v4
      - uses: ./.github/actions/prepare
        with:
          outputs: outputs-simulate
      - run: tools/shards.sh $QUICK whole map
      - run: tar -cf outputs.tar $(tools/shards.sh $QUICK outputs)
      - uses: actions/upload-artifact@v4
        with:
          name: outputs-map
          path: outputs.tar
          retention-days: 5

  plan:
    needs: [build, map]
    runs-on: ubuntu-latest
    timeout-minutes: 360
    strategy:
      fail-fast: true
      matrix:
        shard: ${{ fromJSON(needs.build.outputs.shards) }}
    steps:
      - uses: actions/checkout@v4
      - uses: ./.github/actions/prepare
        with:
          outputs: outputs-map
      - run: tools/shards.sh $QUICK run plan ${{ matrix.shard }} ${{ strategy.job-total }} shard
      - uses: actions/upload-artifact@v4
        with:
          name: shard-plan-${{ matrix.shard }}
          path: shard
          retention-days: 5

  plan-merge:
    needs: [build, plan]
    runs-on: ubuntu-latest
    timeout-minutes: 60
    steps:
      - uses: actions/checkout@v4
      - uses: ./.github/actions/prepare
        with:
          outputs: outputs-map
      - uses: actions/download-artifact@v4
        with:
          pattern: shard-plan-*
          path: out/shards
      - run: tools/shards.sh $QUICK merge plan out/shards/*
      - run: tar -cf outputs.tar $(tools/shards.sh $QUICK outputs)
      - uses: actions/upload-artifact@v4
        with:
          name: outputs-plan
          path: outputs.tar
          retention-days: 5

  localize:
    needs: [build, plan-merge]
    runs-on: ubuntu-latest
    timeout-minutes: 360
    strategy:
      fail-fast: true
      matrix:
        shard: ${{ fromJSON(needs.build.outputs.shards) }}
    steps:
      - uses: actions/checkout@v4
      - uses: ./.github/actions/prepare
        with:
          outputs: outputs-plan
      - run: tools/shards.sh $QUICK run localize ${{ matrix.shard }} ${{ strategy.job-total }} shard
      - uses: actions/upload-artifact@v4
        with:
          name: shard-localize-${{ matrix.shard }}
          path: shard
          retention-days: 5

  localize-merge:
    needs: [build, localize]
    runs-on: ubuntu-latest
    timeout-minutes: 60
    steps:
      - uses: actions/checkout@v4
      - uses: ./.github/actions/prepare
        with:
          outputs: outputs-plan
      - uses: actions/download-artifact@v4
        with:
          pattern: shard-localize-*
          path: out/shards
      - run: tools/shards.sh $QUICK merge localize out/shards/*
      - run: tar -cf outputs.tar $(tools/shards.sh $QUICK outputs)
      - uses: actions/upload-artifact@v4
        with:
          name: outputs-localize
          path: outputs.tar
          retention-days: 5

  analyse:
    needs: [build, localize-merge]
    runs-on: ubuntu-latest
    timeout-minutes: 360
    strategy:
      fail-fast: true
      matrix:
        shard: ${{ fromJSON(needs.build.outputs.shards) }}
    steps:
      - uses: actions/checkout@v4
      - uses: ./.github/actions/prepare
        with:
          outputs: outputs-localize
      - run: tools/shards.sh $QUICK run analyse ${{ matrix.shard }} ${{ strategy.job-total }} shard
      - uses: actions/upload-artifact@v4
        with:
          name: shard-analyse-${{ matrix.shard }}
          path: shard
          retention-days: 5

  page:
    # The analyse merge, then the results page over every phase's outputs.
    needs: [build, analyse]
    runs-on: ubuntu-latest
    timeout-minutes: 60
    steps:
      - uses: actions/checkout@v4
      - uses: ./.github/actions/prepare
        with:
          outputs: outputs-localize
      - uses: actions/download-artifact@v4
        with:
          pattern: shard-analyse-*
          path: out/shards
      - run: tools/shards.sh $QUICK merge analyse out/shards/*
      - run: tools/shards.sh $QUICK whole page
      - uses: actions/upload-artifact@v4
        with:
          name: results-page-tables-figures
          path: |
            results/
            figures/
            out/quick/results/
            out/quick/figures/
