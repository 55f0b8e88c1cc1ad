#!/usr/bin/env python3
# Rewrites JSON Schema files in the layout of schemas/: one property per line, leaf schemas on one
# line. Usage: scripts/format-schema.py schemas/run.schema.json [...]
import json,sys
def compact(x): return json.dumps(x,ensure_ascii=False,separators=(', ',': '))
def fmt(x,ind,key_len=0):
    c=compact(x)
    if not isinstance(x,(dict,list)) or len(c)+ind+key_len<=240 and not (isinstance(x,dict) and any(isinstance(v,dict) and len(compact(v))>60 for v in x.values())):
        return c
    pad=' '*(ind+2)
    if isinstance(x,dict):
        items=[pad+json.dumps(k,ensure_ascii=False)+': '+fmt(v,ind+2,len(k)+4) for k,v in x.items()]
        return '{\n'+',\n'.join(items)+'\n'+' '*ind+'}'
    items=[pad+fmt(v,ind+2) for v in x]
    return '[\n'+',\n'.join(items)+'\n'+' '*ind+']'
for p in sys.argv[1:]:
    s=json.load(open(p))
    open(p,'w').write(fmt(s,0)+'\n')
