# The paper's blocks (Bullard & Thomaz, Sec. II): every object is a flat tile seen from the side.
#
# The paper lists `semicircle` among the shapes, but its demonstrations, its Table III and its numbers
# use `square` (74 hypotheses per action = 5·3·5 − 1 needs exactly four shapes), so altl's fourth
# shape is `square`.
name: blocks
attributes:                      # attribute: [values], in display order
  color: [red, yellow, blue, green]
  size: [small, large]
  shape: [circle, triangle, rectangle, square]
tiles:                           # side-view geometry in cm, looked up by the size
  by: size
  small: {width: 8.0, thickness: 3.0}
  large: {width: 12.0, thickness: 4.0}
table: {surface: 21.0}           # z of the table top, cm
colors:                          # for drawing; quoted, since an unquoted # starts a comment
  red: "#d62728"
  yellow: "#f2c318"
  blue: "#1f77b4"
  green: "#2ca02c"
phrase: [size, color, shape]     # "small blue rectangle"
