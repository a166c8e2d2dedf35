# ---- the RECON sweep (target `sweep`, not part of the default target): every point of
#      config/sweep.yaml is this whole workflow again, under results/sweep/<point>/. Each
#      point is a Snakemake module of the Snakefile with the point's config and that
#      prefix, its rules named sweep_<point>_<rule> (a point's name with _ for . and -).
#      So a point's jobs are jobs of this run, like the default run's: an executor
#      (a cluster's) gets each of them, and a point's finished jobs are not run again.
#      The points are read only where the command line asks for the sweep
#      (sweep_wanted): reading them costs seconds every time Snakemake starts.

import json  # a point's config goes to `tdcbim config --json`


include: "sweep_common.smk"


if POINT is None and sweep_wanted():
    _names = {}
    for _point in SWEEP:
        _other = _names.setdefault(point_rules(_point), _point)
        if _other != _point:
            refuse(
                f"config/sweep.yaml: points {_other} and {_point} give their rules one name"
                f" ({point_rules(_point)}...); rename one"
            )

    for _point, _point_config in SWEEP.items():
        _module = (
            f"{SWEEP_MODULE}{_point}"  # config.smk reads the point back from the name
        )
        _prefix = point_rules(_point)

        module:
            name: _module
            snakefile:
                "../../Snakefile"
            config:
                _point_config
            prefix:
                f"results/sweep/{_point}"

        use rule * from _module as _prefix*

        # the point's jobs of seconds run in the Snakemake process, as the default run's
        workflow.localrules(
            *(f"{_prefix}{r}" for r in LOCAL_RULES if defined(f"{_prefix}{r}"))
        )

    rule sweep_config:
        output:
            config="results/sweep/{point}/config.yaml",
        log:
            "results/sweep/logs/{point}_config.log",
        conda:
            ENV
        params:
            config=lambda wildcards: json.dumps(SWEEP[wildcards.point], sort_keys=True),
        shell:
            "tdcbim config --json {params.config:q} --out {output.config} > {log} 2>&1"

    # ---- every point's claims as numbers: one table and one figure
    rule sweep_summary:
        input:
            metrics=[f"results/sweep/{p}/results/metrics.csv" for p in SWEEP],
        output:
            table="results/sweep/claims.csv",
            png="results/sweep/claims.png",
            pdf="results/sweep/claims.pdf",
        log:
            "results/sweep/logs/summary.log",
        conda:
            ENV
        params:
            points=lambda wildcards, input: " ".join(
                f"--point {p}={m}" for p, m in zip(SWEEP, input.metrics)
            ),
            stem=lambda wildcards, output: os.path.splitext(output.png)[0],
        shell:
            "tdcbim sweep-summary {params.points} --baseline baseline --table {output.table}"
            " --figure {params.stem} 2> {log}"

    # ---- the sweep: every point's whole run and config, and the summary over them
    rule sweep:
        input:
            rules.sweep_summary.output,
            expand(rules.sweep_config.output, point=SWEEP),
            [point_target(p) for p in SWEEP],
