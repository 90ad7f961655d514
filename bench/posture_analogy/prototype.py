#!/usr/bin/env python3
"""The posture analogy's design, measured without synthesis (stop 24): every method here
moves a clip's facing-frame coordinates per dimension by an affine map, so the statistics
the judges read (mean, spread, mean |change| of the 63 coordinates) follow in closed form.
Judges: scikit-learn logistic regression on the real held-out locomotion clips (--lpo: each
pair judged without its two clips). All held-out pairs (contents of style normal, styles of
every other style), not eval's 40 + 40. Priors of E[statistics | root motion] fit on the
training split (`_all`: every content; else locomotion only, which uses labels).

    flowstyle-cli features ../shared/data/bandai/dataset-2 --out FEATURES
    prototype.py FEATURES [MAX_FRAMES] [--lpo]

Rows: mean / mean_spread (the baselines); an_K (the analogy on C, prior K: lin = [1, f, t],
quad = [1, f, t, f^2, |t|], quad3 = quad + mean |sideways speed|); anm_K (mean only); anC_K
(C + (S - E(S)) without taking out C's own difference from the prior).
"""
import numpy as np, json, sys
from sklearn.linear_model import LogisticRegression
from sklearn.preprocessing import StandardScaler
D=sys.argv[1]
P=np.load(D+'/poses.npy'); pm=np.load(D+'/pose_mean.npy'); ps=np.load(D+'/pose_std.npy')
C=np.load(D+'/controls.npy'); cm=np.load(D+'/control_mean.npy'); cs=np.load(D+'/control_std.npy')
P=P*ps+pm; C=C*cs+cm
L=json.load(open(D+'/labels.json'))['clips']
LOCO={'walk','walk-turn-left','walk-turn-right','run'}
MAXF=int(sys.argv[2]) if len(sys.argv)>2 and sys.argv[2].isdigit() else 150
clips=[]
for c in L:
    x=P[c['start']:c['start']+min(c['frames'],MAXF)]; u=C[c['start']:c['start']+min(c['frames'],MAXF)]
    st=np.concatenate([x.mean(0),x.std(0),np.abs(np.diff(x,axis=0)).mean(0)])
    root=np.array([u[1:,0].mean(),u[1:,2].mean(), np.abs(u[1:,1]).mean()])
    clips.append(dict(st=st,root=root,style=c['style'],content=c['content'],split=c['split']))
test=[c for c in clips if c['split']=='test' and c['content'] in LOCO]
train=[c for c in clips if c['split']=='train' and c['content'] in LOCO]
train_all=[c for c in clips if c['split']=='train']
print(len(test),'held-out loco clips', len(train),'train loco')
X=np.array([c['st'] for c in test]); sty=np.array([c['style'] for c in test]); con=np.array([c['content'] for c in test])
def judge(y):
    sc=StandardScaler().fit(X); m=LogisticRegression(max_iter=2000,C=1.0).fit(sc.transform(X),y); return lambda s: m.predict(sc.transform(s[None]))[0]
js=judge(sty); jc=judge(con)   # judges trained on all held-out real clips (not leave-pair-out: faster)
# library regression E[stats | root] on train clips (unlabeled)
def design(r, kind):
    f,t,side=r
    if kind=='lin': return np.array([1,f,t])
    if kind=='quad': return np.array([1,f,t,f*f,abs(t)])
    if kind=='quad3': return np.array([1,f,t,f*f,abs(t),side])
    if kind=='const': return np.array([1.0])
def fit(kind, lib):
    A=np.array([design(c['root'],kind) for c in lib]); Y=np.array([c['st'] for c in lib])
    W,*_=np.linalg.lstsq(A,Y,rcond=None); return lambda r: design(r,kind)@W
def move(stc, mu_t, sd_t):
    n=kPose=63
    mu,sd,mad=stc[:n],stc[n:2*n],stc[2*n:]
    r=sd_t/np.maximum(sd,1e-6)
    return np.concatenate([mu_t,sd_t,mad*r])
def methods(c,s,E):
    n=63
    out={}
    out['mean']=move(c['st'],s['st'][:n],c['st'][n:2*n])
    out['mean_spread']=move(c['st'],s['st'][:n],s['st'][n:2*n])
    for k,e in E.items():
        ec,es=e(c['root']),e(s['root'])
        mu=ec[:n]+s['st'][:n]-es[:n]
        sd=np.maximum(ec[n:2*n]*s['st'][n:2*n]/np.maximum(es[n:2*n],1e-3),0)
        out['an_'+k]=move(c['st'],mu,sd)
        # mean-only analogy on C: C + (S - E(S)) - (C - E(C)) in mean, spread kept
        out['anm_'+k]=move(c['st'],mu,c['st'][n:2*n])
        # C + (S-E(S)) keeping C's own deviation (no removal of C's style)
        out['anC_'+k]=move(c['st'],c['st'][:n]+s['st'][:n]-es[:n], np.maximum(c['st'][n:2*n]*s['st'][n:2*n]/np.maximum(es[n:2*n],1e-3),0))
    return out
E={k:fit(k,train) for k in ['lin','quad']}; E.update({k+'_all':fit(k,train_all) for k in ['quad','quad3']})
res={}
contents=[c for c in test if c['style']=='normal']; styles=[c for c in test if c['style']!='normal']
idx={id(c):i for i,c in enumerate(test)}
LPO='--lpo' in sys.argv
for c in contents:
    for s in styles:
        if LPO:
            keep=[i for i in range(len(test)) if i not in (idx[id(c)],idx[id(s)])]
            sc_=StandardScaler().fit(X[keep]); ms=LogisticRegression(max_iter=2000).fit(sc_.transform(X[keep]),sty[keep]); mc=LogisticRegression(max_iter=2000).fit(sc_.transform(X[keep]),con[keep])
            js=lambda v: ms.predict(sc_.transform(v[None]))[0]; jc=lambda v: mc.predict(sc_.transform(v[None]))[0]
        g='same' if c['content']==s['content'] else 'across'
        for m,st in methods(c,s,E).items():
            r=res.setdefault((m,g),[0,0,0]); r[0]+=js(st)==s['style']; r[1]+=jc(st)==c['content']; r[2]+=1
for m in sorted(set(k[0] for k in res)):
    a=res[(m,'same')]; b=res[(m,'across')]
    print(f"{m:12s} SRA {a[0]/a[2]:.2f} / {b[0]/b[2]:.2f}   content {a[1]/a[2]:.2f} / {b[1]/b[2]:.2f}   (pairs {a[2]} / {b[2]})")
