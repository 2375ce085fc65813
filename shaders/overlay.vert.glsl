#version 330 core
// 2-D geometry in pixels (origin top-left), drawn over the finished 3-D picture. The
// renderer draws upside down (the top row at y = 0, see renderer.cpp), so pixel y grows
// with normalised device y.
layout(location = 0) in vec2 a_pixel;

uniform vec2 u_size;  // width, height in pixels

void main() {
  vec2 ndc = a_pixel / u_size * 2.0 - 1.0;
  gl_Position = vec4(ndc, 0.0, 1.0);
}
