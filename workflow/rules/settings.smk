# ---- the resolved config, every key written out; each job reads only this file
rule settings:
    output:
        "results/config.yaml",
    log:
        "results/logs/settings.log",
    benchmark:
        "results/benchmarks/settings.tsv"
    conda:
        ENV
    params:
        config=json.dumps(config, sort_keys=True),
    shell:
        "tdcbim config --json {params.config:q} --out {output} > {log} 2>&1"
