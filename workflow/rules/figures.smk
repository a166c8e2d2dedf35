# ---- Figure 3a: best fitness per generation, mean +/- sd over runs
rule fig3a:
    input:
        config=rules.settings.output[0],
        evolution=rules.aggregate_evolution.output.evolution,
    output:
        png="figures/fig3a.png",
        pdf="figures/fig3a.pdf",
    log:
        "results/logs/fig3a.log",
    benchmark:
        "results/benchmarks/fig3a.tsv"
    conda:
        ENV
    params:
        stem=lambda wildcards, output: os.path.splitext(output.png)[0],
    shell:
        "tdcbim figure fig3a --evolution {input.evolution} --config {input.config}"
        " --out {params.stem} 2> {log}"
