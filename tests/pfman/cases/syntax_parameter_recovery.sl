// One bad token in a parameter list is one error: the parser recovers at the
// parameter's ',' or ';' (or the list's ')') and reads the rest of the shader.
surface recovery(float Ka = 1, Kd = 0.5 0.25;          // error: expected ',', ';' or ')' after parameter 'Kd', found '0.25'
                 color tint = (1, 1, 1))
{
    Ci = Kd;
}
surface recovery2(float Ka = 1, Kd = * 0.5;            // error: expected an expression, found '*'
                  color ambientColor = (0,0,0), incandescence = (0,0,0);
                  float refractiveIndex = 1 +;          // error: expected an expression, found ';'
                  float gain = 2)
{
    Ci = Ka * ambientColor + incandescence * gain * refractiveIndex;
    Oi = Os;
}
