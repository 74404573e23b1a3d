# The cable task's benchmark (lemmo.eval.benchmark): the paper's Table II and Table I numbers as printed.
table_ii:
  ours: {reasonableness: 1.00, executability: 0.91, success: 0.91, overall: 0.94}
  A: {reasonableness: 0.00, executability: 0.95, success: 0.15, overall: 0.36}
  B: {reasonableness: 0.00, executability: 0.95, success: 0.15, overall: 0.36}
  C: {reasonableness: 1.00, executability: 1.00, success: 0.00, overall: 0.66}
  D: {reasonableness: 0.00, executability: 0.90, success: 0.00, overall: 0.30}
rows:
  insert_U:
    title: Stretch + Insert U
    skills: [[stretch, ""], [insert, U]]
    seed_stream: 0
    paper:
      before: ["stretch f_r > 10 N; insert U f_r < 5 N", 0.00]
      after: ["stretch f_r > 9.5 N; insert U f_r < 2.5 N", 0.90]
  insert_C:
    title: Stretch + Insert C
    skills: [[stretch, ""], [insert, C]]
    seed_stream: 1
    paper:
      before: ["stretch f_r > 10 N; insert C f_r < 10 N", 0.00]
      after: ["stretch f_r > 9.5 N; insert C f_r < 4.5 N", 0.50]
