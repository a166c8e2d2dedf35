import json  # the rule passes its stage's config to `tdcbim config --json`


# ---- the resolved config of each stage (every key written out, only the sections the
#      stage reads), so that a change re-runs only the stages that read it
rule settings:
    output:
        config="results/config/{stage}.yaml",
    log:
        "results/logs/settings_{stage}.log",
    benchmark:
        "results/benchmarks/settings_{stage}.tsv"
    priority: before_all
    conda:
        ENV
    params:
        config=lambda wildcards: json.dumps(
            CFG.stage_dict(wildcards.stage), sort_keys=True
        ),
    shell:
        "tdcbim config --stage {wildcards.stage} --json {params.config:q} --out {output.config} > {log} 2>&1"
