# Pack a lunch: a stack of four tiles from a twelve-attribute pantry, each action's criteria one to
# three attributes long.
#
# Actions are in execution order, the bottom of the stack first. The z means are where the canonical
# stack (a large board, then small tiles: the first objects in value order that meet each action's
# criteria) settles on the table (surface 21 cm, a large tile 4 cm thick, a small one 3 cm), as for
# the sandwich. There are no demonstrations or scenes: the simulated teacher draws its demonstrations
# and each run a random scene.
name: pack-lunch
domain: domains/pantry.yaml
actions:
  - label: board
    criteria: {size: large, material: wood}
    expectations: {mean: [0.0, 22.96], std: [5.0, 2.0]}
  - label: cheese
    criteria: {color: yellow}
    expectations: {mean: [0.0, 26.43], std: [5.0, 2.0]}
  - label: jar
    criteria: {material: glass, temperature: cold, edge: rounded}
    expectations: {mean: [0.0, 29.40], std: [5.0, 2.0]}
  - label: lid
    criteria: {shape: circle, finish: glossy}
    expectations: {mean: [0.0, 32.37], std: [5.0, 2.0]}
options: {scene_objects: 12}     # random scenes of twelve objects: label queries worth asking
