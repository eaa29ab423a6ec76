// The course's displacement functions Fct(x, y) (SPEC §1, E3). Index 0 is the flat surface.
float Fct(int index, vec2 p) {
    float x = p.x;
    float y = p.y;
    if (index == 1) return 0.5 * (x * x - y * y);
    if (index == 2) return x * y * cos(x) * sin(y);
    if (index == 3) return 4.0 * x * y / exp(x * x + y * y);
    if (index == 4) return 0.4 * sin(3.0 * x) * cos(6.0 * y);
    if (index == 5) return 0.2 * exp(sin(5.0 * y) * sin(2.0 * x)) * exp(sin(y) * sin(5.0 * x));
    if (index == 6) {
        float t = x * x + y * y;
        return (1.0 - 5.0 * t) * exp(-t);
    }
    return 0.0;
}
