# The peg task's benchmark (lemmo.eval.benchmark): Table I rows of lemmo's own (the paper has no peg task).
rows:
  insert_tight:
    title: Search + Insert tight
    skills: [[search, ""], [insert, tight]]
    seed_stream: 0
  insert_loose:
    title: Insert loose
    skills: [[insert, loose]]
    seed_stream: 1
