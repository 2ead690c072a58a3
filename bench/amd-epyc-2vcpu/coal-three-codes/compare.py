import json,math
runs=[('LIGGGHTS 3.8, Hertz-Mindlin E = 1e9 Pa (2 ranks)','liggghts'),('millsim DEM, Hertz-Mindlin E = 1e9 Pa','dem_hertz'),('millsim DEM, linear (default)','dem_linear'),('Bullet (default)','bullet')]
keys=[('power_kW_full_mill','kW'),('detach_theta_median_deg','deg'),('shoulder_deg','deg'),('toe_deg','deg'),('theta_B_median_deg','deg'),('com_angle_deg','deg'),('cataracting_ball_fraction','1')]
D={n:json.load(open(f'{n}/summary.json')) for _,n in runs}
def se(d,k):
    m=d.get('measurements',{}).get(k,{})
    return m.get('se', m.get('standard_error'))
print('| run | '+' | '.join(k for k,_ in keys)+' |')
print('|---|'+'---|'*len(keys))
for label,n in runs:
    d=D[n]; cells=[]
    for k,u in keys:
        v=d.get(k); s=se(d,k)
        if v is None: cells.append('-'); continue
        if k=='power_kW_full_mill': s=(d.get('power_W_per_m_stderr') or 0)*6/1000
        cells.append(f'{v:.4g}'+(f' ± {s:.2g}' if s else ''))
    print(f'| {label} | '+' | '.join(cells)+' |')
ref=D['liggghts']
print()
print('Differences from LIGGGHTS (goal: power 5 %, detachment 3 deg, shoulder and toe 5 deg):')
for label,n in runs[1:]:
    d=D[n]
    p=(d['power_kW_full_mill']-ref['power_kW_full_mill'])/ref['power_kW_full_mill']*100
    g=lambda k: d[k]-ref[k]
    ok=lambda c: 'ok' if c else 'OUT'
    print(f"  {label}: power {p:+.1f} % ({ok(abs(p)<=5)}), detachment {g('detach_theta_median_deg'):+.1f} deg ({ok(abs(g('detach_theta_median_deg'))<=3)}), shoulder {g('shoulder_deg'):+.0f} deg ({ok(abs(g('shoulder_deg'))<=5)}), toe {g('toe_deg'):+.0f} deg ({ok(abs(g('toe_deg'))<=5)}), theta_B {g('theta_B_median_deg'):+.1f} deg")
for a,b in [('bullet','dem_linear'),('bullet','dem_hertz'),('dem_linear','dem_hertz')]:
    x,y=D[a],D[b]
    p=(x['power_kW_full_mill']-y['power_kW_full_mill'])/y['power_kW_full_mill']*100
    print(f"  {a} vs {b}: power {p:+.1f} %, detachment {x['detach_theta_median_deg']-y['detach_theta_median_deg']:+.1f}, shoulder {x['shoulder_deg']-y['shoulder_deg']:+.0f}, toe {x['toe_deg']-y['toe_deg']:+.0f}")
print()
for label,n in runs:
    d=D[n]
    print(label, 'partial',d.get('partial'),'flights',d.get('flights_landing'),'wall',round(d.get('wall_s',0)),'dt',d.get('dt_s'),
          'coal p99/max bc %s/%s cc %s/%s'%(d.get('overlap_ball_coal_p99_rel'),d.get('overlap_ball_coal_max_rel'),d.get('overlap_coal_coal_p99_rel'),d.get('overlap_coal_coal_max_rel')))
