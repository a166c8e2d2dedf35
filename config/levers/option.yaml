# Lever: the option-style adult selector (RECON, a study beyond the paper, not the paper's
# mechanism). The adult selector keeps its pick until the colour in view changes or the
# trial ends, and learns once an option, by the SMDP TD error of the return since its
# decision (docs/model.md, "An option-style adult selector"). On top of any config:
#   snakemake --cores 2 --configfile config/paper.yaml config/levers/option.yaml
learning:
  adult_selector: option
