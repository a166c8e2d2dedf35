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
        "tdcbim aggregate {input.logs} --out evolution={output.evolution}"
        " --out elites={output.elites} 2> {log}"


# ---- the learning-test logs into the learning curves and the childhood records
rule aggregate_learning:
    input:
        logs=expand(rules.learn.output.log, learner=LEARNERS, run=RUNS),
    output:
        learning="results/tables/learning.csv",
        childhood="results/tables/childhood.csv",
    log:
        "results/logs/aggregate_learning.log",
    benchmark:
        "results/benchmarks/aggregate_learning.tsv"
    conda:
        ENV
    resources:
        mem_mb=2000,
    shell:
        "tdcbim aggregate {input.logs} --out learning={output.learning}"
        " --out childhood={output.childhood} 2> {log}"


# ---- the trace log into one row per traced step
rule aggregate_traces:
    input:
        logs=expand(rules.trace.output.log, traced=TRACED),
    output:
        traces="results/tables/traces.csv",
    log:
        "results/logs/aggregate_traces.log",
    benchmark:
        "results/benchmarks/aggregate_traces.tsv"
    conda:
        ENV
    shell:
        "tdcbim aggregate {input.logs} --out traces={output.traces} 2> {log}"


# ---- the claims table, from the tables
rule summary:
    input:
        config=expand(rules.settings.output.config, stage="report"),
        evolution=rules.aggregate_evolution.output.evolution,
        elites=rules.aggregate_evolution.output.elites,
        learning=rules.aggregate_learning.output.learning,
        childhood=rules.aggregate_learning.output.childhood,
        traces=rules.aggregate_traces.output.traces,
    output:
        md="results/summary.md",
        csv=report(
            "results/summary.csv", caption="../report/summary.rst", category="Claims"
        ),
        metrics="results/metrics.csv",
    log:
        "results/logs/summary.log",
    benchmark:
        "results/benchmarks/summary.tsv"
    conda:
        ENV
    shell:
        "tdcbim summarize --config {input.config} --evolution {input.evolution}"
        " --elites {input.elites} --learning {input.learning} --childhood {input.childhood}"
        " --traces {input.traces} --md {output.md} --csv {output.csv}"
        " --metrics {output.metrics} 2> {log}"


# ---- every log audited, and every table checked against a rebuild from its logs
rule audit:
    input:
        evolution=rules.aggregate_evolution.input.logs,
        learning=rules.aggregate_learning.input.logs,
        trace=rules.aggregate_traces.input.logs,
        evolution_table=rules.aggregate_evolution.output.evolution,
        elites=rules.aggregate_evolution.output.elites,
        learning_table=rules.aggregate_learning.output.learning,
        childhood=rules.aggregate_learning.output.childhood,
        traces=rules.aggregate_traces.output.traces,
    output:
        report="results/audit.txt",
    log:
        "results/logs/audit.log",
    benchmark:
        "results/benchmarks/audit.tsv"
    conda:
        ENV
    shell:
        "tdcbim audit {input.evolution} --table evolution={input.evolution_table}"
        " --table elites={input.elites}"
        " --logs {input.learning} --table learning={input.learning_table}"
        " --table childhood={input.childhood}"
        " --logs {input.trace} --table traces={input.traces}"
        " --out {output.report} 2> {log}"
