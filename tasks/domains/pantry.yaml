# A pantry of tiles with twelve attributes: the blocks' colour, size and shape, and nine more that a
# person might sort food by. Criteria over so many attributes are short (one to three constraints)
# while 2^12 − 1 = 4095 hypotheses fit one demonstration: the task where a prior that expects short
# criteria, and a table known to hold a usable object, save questions.
name: pantry
attributes:                      # attribute: [values], in display order; every value word is unique
  color: [red, yellow, blue, green]
  size: [small, large]
  shape: [circle, triangle, rectangle, square]
  material: [wood, metal, plastic, glass]
  pattern: [plain, striped, dotted]
  finish: [matte, glossy]
  weight: [light, heavy]
  temperature: [cold, warm]
  texture: [smooth, rough]
  edge: [sharp, rounded]
  age: [new, used]
  origin: [local, imported]
tiles:                           # side-view geometry in cm, looked up by the size (as the blocks)
  by: size
  small: {width: 8.0, thickness: 3.0}
  large: {width: 12.0, thickness: 4.0}
table: {surface: 21.0}           # z of the table top, cm
colors:                          # for drawing; quoted, since an unquoted # starts a comment
  red: "#d62728"
  yellow: "#f2c318"
  blue: "#1f77b4"
  green: "#2ca02c"
phrase: [size, color, pattern, finish, texture, edge, weight, temperature, age, origin, material, shape]
