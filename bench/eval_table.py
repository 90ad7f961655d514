#!/usr/bin/env python3
# The table of bench/eval_shipped.sh's runs: each transfer variant beside the baselines (those
# of the first variant's run; they do not depend on the variant). usage: bench/eval_table.py [RESULTS_DIR] [TAG]
import json,sys,os
d = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), 'results')
order=['plain','zero-init','strength-0.5','strength-1.5','temperature-0.7','statistics','statistics-strength-1.5','statistics-temperature-0.7','sampled',
       'style-start','style-start-0.5-temperature-0.7','style-start-0.75-temperature-0.7','style-start-temperature-0.7',
       'style-start-temperature-0.5','style-start-temperature-0.3','style-start-temperature-0','style-start-statistics',
       'style-start-strength-1.5','style-start-sampled-temperature-0.7','style-start-temperature-0.7-foot-lock']
tag = sys.argv[2] if len(sys.argv) > 2 else ''
rows=[]
base=None
for v in order:
    f=os.path.join(d, 'eval-shipped-%s%s.json' % (v, tag))
    if not os.path.exists(f): continue
    j=json.load(open(f))
    S={(s['group'],s['method']):s for s in j['summary']}
    if base is None: base=(j,S)
    rows.append(('flow: '+v,S,'flow'))
j,S=base
for m in ['content','style','match_mean_spread','match_mean']:
    rows.append(('baseline: '+m,S,m))
print('| variant | SRA same | SRA across | content acc same | content acc across | SC | CC | sliding / C | jitter / C | NLL out | goals |')
print('|---|---|---|---|---|---|---|---|---|---|---|')
for name,S,m in rows:
    a=S[('same',m)]; b=S[('across',m)]; al=S[('all',m)]
    goals = a['sra']>=0.9 and b['sra']>=0.7 and min(a['content_accuracy'],b['content_accuracy'])>=0.95 and al['sliding_ratio']<=1.0 and al['jitter_ratio']<=1.2
    print('| %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %s |'%(name,a['sra'],b['sra'],a['content_accuracy'],b['content_accuracy'],al['sc'],al['cc'],al['sliding_ratio'],al['jitter_ratio'],al['nll_per_dim'],'all met' if goals else 'no'))
print()
print('pairs: %d same, %d across; held-out NLL %.3f nats/dim over %d frames; judges: %d clips, LOO style %.3f content %.3f'%(S[('same','flow')]['pairs'],S[('across','flow')]['pairs'],j['held_out_nll_per_dim'],j['held_out_nll_frames'],j['judges']['clips'],j['judges']['style_loo_accuracy'],j['judges']['content_loo_accuracy']))
