# Issue 20 item 3: the paper scale with each expert's childhood reward credited per distance (RECON lever)
life:
  reinforcer_credit: distance
