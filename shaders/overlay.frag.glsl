#version 330 core
uniform vec4 u_color;  // linear RGB, alpha

out vec4 fragment;

void main() { fragment = vec4(u_color.rgb * u_color.a, u_color.a); }
