/* Absorbs light along a ray: what it brings back dims by exp(-density * its length). */
volume absorb(float density = 1)
{
    Ci *= exp(-density * length(I));
}
