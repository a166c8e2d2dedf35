# Where the jobs find `tdcbim`: the environment that runs Snakemake (the bin folder of its
# Python goes first on PATH, whatever PATH held); with --use-conda the activated
# environment's own bin folder goes before it (ENV, each rule's `conda:`).

import os
import sys


envvars:
    "PATH",


os.environ["PATH"] = os.pathsep.join(
    [os.path.dirname(sys.executable), os.environ.get("PATH", "")]
)

ENV = "../envs/tdcbim.yaml"
