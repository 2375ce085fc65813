#version 330 core
// 2-D geometry in pixels (origin top-left), drawn over the finished 3-D picture.
layout(location = 0) in vec2 a_pixel;

uniform vec2 u_size;  // width, height in pixels

void main() {
  vec2 ndc = vec2(a_pixel.x / u_size.x * 2.0 - 1.0, 1.0 - a_pixel.y / u_size.y * 2.0);
  gl_Position = vec4(ndc, 0.0, 1.0);
}
