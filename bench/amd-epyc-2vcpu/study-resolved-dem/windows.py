import csv,sys,statistics as st
def med(d):
    return st.median(d) if d else float('nan')
# usage: python3 windows.py RUNDIR/flights.csv ...  (the median theta_B of the landing flights by time of D,
# unwrapped into [90, 450), with its IQR standard error, in the windows below)
for run in sys.argv[1:]:
    rows=list(csv.DictReader(open(run)))
    rows=[r for r in rows if r['lands_below_axis']=='1' and r['in_window']=='1']
    out=[]
    for a,b in [(1,5),(5,13),(13,25),(25,37),(37,49),(49,61),(61,73)]:
        th=[ (float(r['theta_B_deg']) if float(r['theta_B_deg'])>=90 else float(r['theta_B_deg'])+360) for r in rows if a<=float(r['t_D_s'])<b]
        if th:
            q=st.quantiles(th,n=4) if len(th)>3 else [float('nan')]*3
            se=1.2533*(q[2]-q[0])/1.349/len(th)**0.5
            out.append(f"{a}-{b}s: {med(th):6.1f}±{se:4.1f} (n={len(th)})")
    print(run.split('/')[-2], ' | '.join(out))
