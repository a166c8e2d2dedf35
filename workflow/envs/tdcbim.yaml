# For users who run the workflow with --use-conda: one environment for every rule.
# The pins are those of environment.lock (a test checks that they agree); pip installs
# tdcbim itself from this checkout. Not tried here (no conda on our machines).
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - numpy==2.3.5
      - numba==0.68.1
      - pandas==3.1.2
      - matplotlib==3.11.2
      - mcap==1.6.0
      - snakemake==9.27.1
      - pyyaml==6.0.4
      - jsonschema==4.26.0
      - pytest==9.2.0
      - scipy==1.17.1
      - snakefmt==2.1.0
      - setuptools==84.2.1
      - pre-commit==4.7.0
      - import-linter==2.17
      - ruff==0.17.7
      - gymnasium==1.4.0
      - -e ../..
