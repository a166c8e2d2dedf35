# ---- the evolution logs (only them) into pandas tables, each with its provenance record
#      (<table>.csv.provenance.json); a log of another config is refused by name
rule aggregate_evolution:
    input:
        config=expand(rules.settings.output.config, stage="evolve"),
        logs=expand(rules.evolve.output.log, condition=CONDITIONS, run=RUNS),
    output:
        evolution="results/tables/evolution.csv",
        elites="results/tables/elites.csv",
        provenance=provenance_records("evolution", "elites"),
    log:
        "results/logs/aggregate_evolution.log",
    benchmark:
        "results/benchmarks/aggregate_evolution.tsv"
    conda:
        ENV
    resources:
        mem_mb=1000,
    shell:
        "tdcbim aggregate {input.logs} --config {input.config} --out evolution={output.evolution}"
        " --out elites={output.elites} 2> {log}"


# ---- the learning-test logs into the learning curves and the childhood records
rule aggregate_learning:
    input:
        config=expand(rules.settings.output.config, stage="learn"),
        logs=learning_logs,
    output:
        learning="results/tables/learning.csv",
        childhood="results/tables/childhood.csv",
        provenance=provenance_records("learning", "childhood"),
    log:
        "results/logs/aggregate_learning.log",
    benchmark:
        "results/benchmarks/aggregate_learning.tsv"
    conda:
        ENV
    resources:
        mem_mb=2000,
    shell:
        "tdcbim aggregate {input.logs} --config {input.config} --out learning={output.learning}"
        " --out childhood={output.childhood} 2> {log}"


# ---- the trace log into one row per traced step
rule aggregate_traces:
    input:
        config=expand(rules.settings.output.config, stage="trace"),
        logs=expand(rules.trace.output.log, traced=TRACED),
    output:
        traces="results/tables/traces.csv",
        provenance=provenance_records("traces"),
    log:
        "results/logs/aggregate_traces.log",
    benchmark:
        "results/benchmarks/aggregate_traces.tsv"
    conda:
        ENV
    shell:
        "tdcbim aggregate {input.logs} --config {input.config} --out traces={output.traces} 2> {log}"


# ---- every log audited (and made with this config), and every table checked against a
#      rebuild from its logs and its provenance record. Nothing downstream (summary,
#      figures) is built unless it passes; and results/audit.txt names each file's sha256:
#      when one has changed or gone since, the audit runs again (freshness.smk: `certified`).
#      It replays the default sample (lives the logs name, lived again, at most a tenth of
#      the run's cost) and writes its certificate, results/replay.json and replay.md. The
#      best curve's logs and table are in, but where a restored run leaves it out (BEST_CURVE).
rule audit:
    input:
        config=expand(rules.settings.output.config, stage="report"),
        evolution=rules.aggregate_evolution.input.logs,
        learning=rules.aggregate_learning.input.logs,
        trace=rules.aggregate_traces.input.logs,
        composition=rules.aggregate_composition.input.logs,
        evolution_table=rules.aggregate_evolution.output.evolution,
        elites=rules.aggregate_evolution.output.elites,
        learning_table=rules.aggregate_learning.output.learning,
        childhood=rules.aggregate_learning.output.childhood,
        traces=rules.aggregate_traces.output.traces,
        composition_table=rules.aggregate_composition.output.composition,
        followers=rules.aggregate_composition.output.followers,
        best_curve=BEST_CURVE_LOGS,
        best_curve_table=BEST_CURVE_TABLE,
        provenance=[
            rules.aggregate_evolution.output.provenance,
            rules.aggregate_learning.output.provenance,
            rules.aggregate_traces.output.provenance,
            rules.aggregate_composition.output.provenance,
            BEST_CURVE_RECORD,
        ],
    output:
        report="results/audit.txt",
        certificate="results/replay.json",
        certificate_md="results/replay.md",
    log:
        "results/logs/audit.log",
    benchmark:
        "results/benchmarks/audit.tsv"
    conda:
        ENV
    threads: MAX_THREADS
    params:
        certified=certified,
        best_curve=lambda wildcards, input: (
            f" --logs {input.best_curve} --table best_curve={input.best_curve_table}"
            if BEST_CURVE
            else ""
        ),
    shell:
        "tdcbim audit {input.evolution} --table evolution={input.evolution_table}"
        " --table elites={input.elites}"
        " --logs {input.learning} --table learning={input.learning_table}"
        " --table childhood={input.childhood}"
        " --logs {input.trace} --table traces={input.traces}"
        " --logs {input.composition} --table composition={input.composition_table}"
        " --table followers={input.followers}{params.best_curve}"
        " --config {input.config} --replay --threads {threads}"
        " --certificate {output.certificate} --out {output.report} 2> {log}"


# ---- the claims table, from the tables, once the audit has passed them
rule summary:
    input:
        audit=rules.audit.output.report,
        config=expand(rules.settings.output.config, stage="report"),
        evolution=rules.aggregate_evolution.output.evolution,
        elites=rules.aggregate_evolution.output.elites,
        learning=rules.aggregate_learning.output.learning,
        childhood=rules.aggregate_learning.output.childhood,
        traces=rules.aggregate_traces.output.traces,
        composition=rules.aggregate_composition.output.composition,
        followers=rules.aggregate_composition.output.followers,
        best_curve=BEST_CURVE_TABLE,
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
    params:
        best_curve=lambda wildcards, input: (
            f" --best_curve {input.best_curve}" if BEST_CURVE else ""
        ),
    shell:
        "tdcbim summarize --config {input.config} --evolution {input.evolution}"
        " --elites {input.elites} --learning {input.learning} --childhood {input.childhood}"
        " --traces {input.traces} --composition {input.composition} --followers {input.followers}"
        "{params.best_curve} --md {output.md} --csv {output.csv}"
        " --metrics {output.metrics} 2> {log}"
