# ---- beyond the paper: the adult sweep (experiments/adult_sweep.py; not part of the
#      default target):   snakemake --cores 2 adult_sweep
#      Each run's final elite (this workflow's evolution logs, or a restored run's) lives
#      its adult phase again under each cell of plan.adult_cells, the adult selector's
#      mode, actor rate and critic rate, after the same childhood as its composition
#      lives. Everything goes under results/adult_sweep/: the logs, the table, its audit
#      (with a replay of a seeded sample), the read-out and its figure.

from tdcbim.experiments.plan import ADULT_CONDITIONS  # no model


# ---- one run's final elite under every cell (resumable; `tdcbim adult-sweep --help`)
rule adult_sweep_life:
    input:
        config=expand(rules.settings.output.config, stage="adult"),
        evolution=rules.evolve.output.log,
    output:
        log="results/adult_sweep/{condition}/run{run}.mcap",
    log:
        "results/logs/adult_sweep/{condition}_run{run}.log",
    benchmark:
        "results/benchmarks/adult_sweep/{condition}_run{run}.tsv"
    priority: longest_first(adult_sweep_job_steps)
    conda:
        ENV
    threads: job_threads(CFG.evolution.reevaluations)
    resources:
        mem_mb=500,
        runtime=adult_sweep_minutes,
    shell:
        "tdcbim adult-sweep --config {input.config} --condition {wildcards.condition}"
        " --run {wildcards.run} --evolution {input.evolution} --threads {threads}"
        " --out {output.log} 2> {log}"


# ---- the logs into the adult_sweep table
rule aggregate_adult_sweep:
    input:
        config=expand(rules.settings.output.config, stage="adult"),
        logs=expand(
            rules.adult_sweep_life.output.log, condition=ADULT_CONDITIONS, run=RUNS
        ),
    output:
        table="results/adult_sweep/tables/adult_sweep.csv",
        provenance="results/adult_sweep/tables/adult_sweep.csv.provenance.json",
    log:
        "results/logs/adult_sweep/aggregate.log",
    benchmark:
        "results/benchmarks/adult_sweep/aggregate.tsv"
    conda:
        ENV
    resources:
        mem_mb=1000,
    shell:
        "tdcbim aggregate {input.logs} --config {input.config} --out adult_sweep={output.table} 2> {log}"


# ---- the logs audited beside their evolution logs, a seeded sample of their own lives
#      lived again (a tenth of their cost: the evolution logs are the run's, replayed by
#      its own audit), and the table checked against a rebuild
rule audit_adult_sweep:
    input:
        config=expand(rules.settings.output.config, stage="report"),
        evolution=expand(rules.evolve.output.log, condition=ADULT_CONDITIONS, run=RUNS),
        logs=rules.aggregate_adult_sweep.input.logs,
        table=rules.aggregate_adult_sweep.output.table,
        provenance=rules.aggregate_adult_sweep.output.provenance,
    output:
        report="results/adult_sweep/audit.txt",
        certificate="results/adult_sweep/replay.json",
        certificate_md="results/adult_sweep/replay.md",
    log:
        "results/logs/adult_sweep/audit.log",
    benchmark:
        "results/benchmarks/adult_sweep/audit.tsv"
    conda:
        ENV
    threads: MAX_THREADS
    shell:
        "tdcbim audit {input.evolution} --logs {input.logs} --table adult_sweep={input.table}"
        " --config {input.config} --replay --replay-kind adult --threads {threads}"
        " --certificate {output.certificate} --out {output.report} 2> {log}"


# ---- the read-out: the composition gain per condition and cell, once the audit passed
rule adult_sweep_summary:
    input:
        audit=rules.audit_adult_sweep.output.report,
        config=expand(rules.settings.output.config, stage="adult"),
        table=rules.aggregate_adult_sweep.output.table,
    output:
        md="results/adult_sweep/summary.md",
        csv="results/adult_sweep/summary.csv",
        png="results/adult_sweep/adult_sweep.png",
        pdf="results/adult_sweep/adult_sweep.pdf",
    log:
        "results/logs/adult_sweep/summary.log",
    benchmark:
        "results/benchmarks/adult_sweep/summary.tsv"
    conda:
        ENV
    shell:
        "tdcbim adult-summary --adult_sweep {input.table} --config {input.config}"
        " --md {output.md} --csv {output.csv} --figure results/adult_sweep/adult_sweep 2> {log}"


rule adult_sweep:
    input:
        rules.adult_sweep_summary.output,
