/* Green, whatever the primitive's colour: shaded, a surface shows this; met in the
 * "primitive" hit mode, its Cs. */
surface green()
{
    Ci = color(0, 1, 0);
    Oi = 1;
}
