#version 450
// Control points pass through unchanged: the TCS and TES work on the cage.
layout(location = 0) in vec3 in_position;
layout(location = 0) out vec3 v_position;

void main() {
    v_position = in_position;
}
