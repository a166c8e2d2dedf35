# After the Snakefile's `all`: the target made of it (`baselines`), where a run's claims
# table is (print_claims, local.smk), and the local rules.


# ---- the default target with the flat baseline of another library, PPO (baselines.smk)
rule baselines:
    input:
        baseline_logs(),
        rules.all.input,


# ---- where the result is: the claims table and its verdicts, after a run that made it
onsuccess:
    print_claims()


# ---- on a cluster, the jobs of seconds run in the Snakemake process itself
#      (LOCAL_RULES, local.smk; a sweep point's in sweep.smk)
if POINT is None:
    workflow.localrules(*(name for name in LOCAL_RULES if defined(name)))
