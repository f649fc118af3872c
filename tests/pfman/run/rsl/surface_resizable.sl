// RenderMan's resizable arrays where the length is known at compile time:
// a[] from its initialiser, push, pop, resize, arraylength.
// run: grow
// oracle: surface_resizable
surface grow(output varying float total = 0; output varying float len = 0;
             output varying float last = 0; output varying float popped = 0)
{
    float a[] = {s, t};
    push(a, s * t);
    push(a, 2);
    float n1 = arraylength(a);
    popped = pop(a);
    push(a, 5);
    push(a, s + 1);
    float b[];
    push(b, t);
    resize(b, 3);
    len = n1 * 10 + arraylength(a) + arraylength(b) * 100;
    total = a[0] + a[1] + a[2] + a[3] + a[4] + b[0] + b[2];
    last = a[4];
    Ci = 0;
    Oi = 1;
}
