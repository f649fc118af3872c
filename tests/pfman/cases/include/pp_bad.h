/* An included file with an error in it (for pp_error_in_include.sl). */
float broken(float x)
{
    return x + undefined_thing;
}
