# The same check the project's own CI runs: a clean checkout, then .ci/run (which calls make test).
name: ci
on:
  push:
  pull_request:
jobs:
  test:
    runs-on: ubuntu-latest
    timeout-minutes: 90
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: make test
        # GitHub's Ubuntu images ship Google Chrome; the browser tests take its path from KIN_CHROMIUM
        env:
          KIN_CHROMIUM: /usr/bin/google-chrome
        run: bash .ci/run
