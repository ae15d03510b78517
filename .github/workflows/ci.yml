# CI is `.ci/run`, which is `cargo xtask test`: the same command as on a
# developer's machine. Debian, because the browser tests install Debian's
# chromium and chromium-driver with apt. Not yet run on GitHub (see README).
name: CI
on:
  push:
  pull_request:
jobs:
  test:
    runs-on: ubuntu-latest
    container: debian:bookworm
    steps:
      - run: apt-get update && apt-get install -y --no-install-recommends ca-certificates curl git build-essential python3
      - uses: actions/checkout@v4
      - run: curl --proto '=https' --tlsv1.2 -sSf https://sh.rustup.rs | sh -s -- -y --profile minimal
      - run: echo "$HOME/.cargo/bin" >> "$GITHUB_PATH"
      - run: .ci/run
