# The cap task's benchmark (lemmo.eval.benchmark): the paper's Table II and Table I numbers as printed.
table_ii:
  ours: {reasonableness: 1.00, executability: 1.00, success: 1.00, overall: 1.00}
  A: {reasonableness: 0.00, executability: 0.00, success: 0.00, overall: 0.00}
  B: {reasonableness: 0.00, executability: 0.00, success: 0.00, overall: 0.00}
  C: {reasonableness: 1.00, executability: 1.00, success: 0.00, overall: 0.66}
  D: {reasonableness: 1.00, executability: 1.00, success: 0.00, overall: 0.66}
rows:
  tighten:
    title: Tighten
    skills: [[tighten, ""]]
    seed_stream: 2
    paper:
      before: ["tau_r > 0.02 N*m", 0.00]
      after: ["tau_r > 2 N*m", 1.00]
