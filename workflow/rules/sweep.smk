# ---- the RECON sweep (target `sweep`, not part of the default target): every point of
#      config/sweep.yaml is the whole workflow, run under results/sweep/<point>/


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


# one point: the whole default target of this workflow, in the point's own folder (a
# nested Snakemake, resumable like any run: the same command again finishes it)
rule sweep_point:
    input:
        config=rules.sweep_config.output.config,
    output:
        summary="results/sweep/{point}/results/summary.csv",
        metrics="results/sweep/{point}/results/metrics.csv",
    log:
        "results/sweep/logs/{point}.log",
    benchmark:
        "results/sweep/benchmarks/{point}.tsv"
    conda:
        ENV
    threads: 1024  # all the cores Snakemake was given (it caps a job's threads at --cores)
    params:
        snakemake=f"{sys.executable} -m snakemake",
        snakefile=workflow.main_snakefile,
        folder=lambda wildcards: f"results/sweep/{wildcards.point}",
    shell:
        "{params.snakemake} --snakefile {params.snakefile} --directory {params.folder}"
        " --configfile $(realpath {input.config}) --cores {threads} > {log} 2>&1"


# ---- every point's claims as numbers: one table and one figure
rule sweep_summary:
    input:
        metrics=expand(rules.sweep_point.output.metrics, point=SWEEP),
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


rule sweep:
    input:
        rules.sweep_summary.output,
