# Make a sandwich: the paper's Table I (ground truth), Fig. 2 (demonstrations), Table III (scene).
#
# Actions are in execution order, the bottom of the stack first; the paper's Table I lists them
# top-down. The paper's z means are 24 (bread, bottom), 27 (cheese), 32 (meat) and 35 (bread, top);
# the means below are where the canonical stack settles on altl's table (surface 21 cm, a large tile
# 4 cm thick, a small one 3 cm). The x means and the standard deviations are Table I's.
name: make-sandwich
domain: domains/blocks.yaml
actions:
  - label: bread (bottom)
    criteria: {shape: rectangle}
    expectations: {mean: [0.0, 22.96], std: [5.0, 2.0]}
  - label: cheese
    criteria: {color: yellow, size: small}
    expectations: {mean: [0.0, 26.43], std: [5.0, 2.0]}
  - label: meat
    criteria: {color: red, shape: circle}
    expectations: {mean: [0.0, 29.40], std: [5.0, 2.0]}
  - label: bread (top)
    criteria: {shape: rectangle}
    expectations: {mean: [0.0, 32.37], std: [5.0, 2.0]}
demonstrations:                  # Fig. 2, one object per action in execution order
  - [large blue rectangle, small yellow triangle, small red circle, small green rectangle]
  # demo two changes the bottom bread's colour, the cheese's shape, the meat's size and the top bread's colour
  - [large green rectangle, small yellow square, large red circle, small yellow rectangle]
scenes:
  paper:                         # Table III
    - {id: 1, size: small, color: blue, shape: rectangle}     # intended: bread (top)
    - {id: 2, size: small, color: red, shape: circle}         # intended: meat
    - {id: 3, size: small, color: yellow, shape: circle}      # intended: cheese
    - {id: 4, size: large, color: green, shape: rectangle}    # intended: bread (bottom)
# options: {confidence_threshold: 0.7}   # overrides of the learner's defaults (docs/task-files.md)
