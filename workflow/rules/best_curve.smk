# ---- the best curve without the winner's curse: each generation's best genome of one
#      run lived again on fresh seeds (resumable; see `tdcbim best-curve --help`). A
#      published run restored without best-curve logs is rebuilt without them (BEST_CURVE).

from tdcbim.experiments.plan import best_curve_generations  # no model


rule best_curve:
    input:
        config=expand(rules.settings.output.config, stage="reevaluate"),
        evolution=rules.evolve.output.log,
    output:
        log="results/best_curve/{condition}/run{run}.mcap",
    log:
        "results/logs/best_curve/{condition}_run{run}.log",
    benchmark:
        "results/benchmarks/best_curve/{condition}_run{run}.tsv"
    priority: longest_first(best_curve_job_steps)
    conda:
        ENV
    threads: job_threads(len(best_curve_generations(CFG)) * CFG.best_curve.lives)
    resources:
        mem_mb=500,
        runtime=best_curve_minutes,
    shell:
        "tdcbim best-curve --config {input.config} --condition {wildcards.condition}"
        " --run {wildcards.run} --evolution {input.evolution} --threads {threads}"
        " --out {output.log} 2> {log}"


# ---- the best-curve logs into the best_curve table
rule aggregate_best_curve:
    input:
        config=expand(rules.settings.output.config, stage="reevaluate"),
        logs=expand(rules.best_curve.output.log, condition=CONDITIONS, run=RUNS),
    output:
        best_curve="results/tables/best_curve.csv",
        provenance=provenance_records("best_curve"),
    log:
        "results/logs/aggregate_best_curve.log",
    benchmark:
        "results/benchmarks/aggregate_best_curve.tsv"
    conda:
        ENV
    resources:
        mem_mb=1000,
    shell:
        "tdcbim aggregate {input.logs} --config {input.config} --out best_curve={output.best_curve} 2> {log}"


# what the audit and the claims table read of the best curve: nothing where it is left out
BEST_CURVE_LOGS = rules.aggregate_best_curve.input.logs if BEST_CURVE else []
BEST_CURVE_TABLE = rules.aggregate_best_curve.output.best_curve if BEST_CURVE else []
BEST_CURVE_RECORD = rules.aggregate_best_curve.output.provenance if BEST_CURVE else []
