# Serve coffee: the paper's Table I (ground truth), Fig. 2 (demonstrations), Table III (scene).
#
# Actions are in execution order, the bottom of the stack first; the paper's Table I lists them
# top-down. The paper lists the cup's shape as `semicircle` but its demonstrations and Table III use
# `square`, and so does altl. The paper's z means are 23 (saucer), 28 (cup) and 34
# (coffee); the means below are where the canonical stack settles on altl's table (surface 21 cm, a
# large tile 4 cm thick, a small one 3 cm). The x means and the standard deviations are Table I's.
name: serve-coffee
domain: domains/blocks.yaml
actions:
  - label: saucer
    criteria: {size: large}
    expectations: {mean: [0.0, 22.96], std: [5.0, 2.0]}
  - label: cup
    criteria: {shape: square}
    expectations: {mean: [0.0, 26.43], std: [5.0, 2.0]}
  - label: coffee
    criteria: {color: blue, shape: triangle}
    expectations: {mean: [0.0, 29.40], std: [5.0, 2.0]}
demonstrations:                  # Fig. 2, one object per action in execution order
  - [large green rectangle, small yellow square, small blue triangle]
  # demo two changes the saucer's shape, the cup's size and the coffee's size
  - [large green square, large yellow square, large blue triangle]
scenes:
  paper:                         # Table III, with the paper's ids
    - {id: 2, object: small blue triangle}     # intended: coffee
    - {id: 1, object: small green square}      # intended: cup
    - {id: 3, object: large red rectangle}     # intended: saucer
