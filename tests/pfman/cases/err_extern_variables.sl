float bad()
{
    extern float Kd;        // error: extern variable 'Kd' is not a standard parameter: pfman functions see the standard parameters
    extern color P;         // error: extern variable 'P' is declared color, but the standard parameter 'P' is a point
    extern point Q, s;      // error: extern variable 'Q' is not a standard parameter  // error: extern variable 's' is declared point, but the standard parameter 's' is a float
    return 1;
}
surface usesbad() { Ci = bad(); }
