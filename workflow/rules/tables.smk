# ---- the evolution logs (only them) into pandas tables
rule aggregate_evolution:
    input:
        logs=expand(rules.evolve.output.log, condition=CONDITIONS, run=RUNS),
    output:
        evolution="results/tables/evolution.csv",
        elites="results/tables/elites.csv",
    log:
        "results/logs/aggregate_evolution.log",
    benchmark:
        "results/benchmarks/aggregate_evolution.tsv"
    conda:
        ENV
    resources:
        mem_mb=1000,
    shell:
        "tdcbim aggregate {input.logs} --out-evolution {output.evolution}"
        " --out-elites {output.elites} 2> {log}"


# ---- the claims table, from the tables
rule summary:
    input:
        config=rules.settings.output[0],
        evolution=rules.aggregate_evolution.output.evolution,
        elites=rules.aggregate_evolution.output.elites,
    output:
        md="results/summary.md",
        csv="results/summary.csv",
    log:
        "results/logs/summary.log",
    benchmark:
        "results/benchmarks/summary.tsv"
    conda:
        ENV
    shell:
        "tdcbim summarize --config {input.config} --evolution {input.evolution}"
        " --elites {input.elites} --md {output.md} --csv {output.csv} 2> {log}"
