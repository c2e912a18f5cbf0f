/* window.sl -- shows what lies behind it by tracing straight on along I. */
surface window()
{
    Ci = trace(P, normalize(I));
    Oi = 1;
}
