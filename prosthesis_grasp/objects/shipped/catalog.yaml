version: 1
split_config:
  seed: 0
  unseen_fraction: 0.25
  held_out_categories:
  - cup
  - irregular
splits:
  instance:
    seen:
    - ball_00
    - ball_01
    - ball_03
    - bottle_01
    - bottle_02
    - bottle_03
    - bowl_00
    - bowl_02
    - bowl_03
    - box_00
    - box_01
    - box_02
    - can_01
    - can_02
    - can_03
    - cup_01
    - cup_02
    - cup_03
    - cylinder_00
    - cylinder_02
    - cylinder_03
    - irregular_00
    - irregular_01
    - irregular_03
    - mug_00
    - mug_01
    - mug_03
    unseen:
    - ball_02
    - bottle_00
    - bowl_01
    - box_03
    - can_00
    - cup_00
    - cylinder_01
    - irregular_02
    - mug_02
  category:
    train_categories:
    - ball
    - bottle
    - bowl
    - box
    - can
    - cylinder
    - mug
    test_categories:
    - cup
    - irregular
    seen:
    - ball_00
    - ball_01
    - ball_02
    - ball_03
    - bottle_00
    - bottle_01
    - bottle_02
    - bottle_03
    - bowl_00
    - bowl_01
    - bowl_02
    - bowl_03
    - box_00
    - box_01
    - box_02
    - box_03
    - can_00
    - can_01
    - can_02
    - can_03
    - cylinder_00
    - cylinder_01
    - cylinder_02
    - cylinder_03
    - mug_00
    - mug_01
    - mug_02
    - mug_03
    unseen:
    - cup_00
    - cup_01
    - cup_02
    - cup_03
    - irregular_00
    - irregular_01
    - irregular_02
    - irregular_03
objects:
- name: bottle_00
  category: bottle
  visual_mesh: assets/bottle_00/visual.obj
  collision_file: assets/bottle_00/collision.npz
  mass: 0.5055715616377621
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -1.3010426069826053e-18
  - -2.168404344971009e-19
  - 0.07676917254802075
  inertia:
  - 0.0011586716278215966
  - 0.0011586716278215966
  - 0.00023754202615060274
  - -6.90086414422986e-21
  - 3.9433509395599205e-21
  - 8.763002087910935e-22
  scale: 1.0
  metadata:
    bbox_min:
    - -0.03182177012392873
    - -0.03182177012392873
    - 0.0
    bbox_max:
    - 0.03182177012392873
    - 0.03182177012392873
    - 0.18348933568819353
    critical_dimension: 0.06333707920601497
    volume: 0.00047723256236791766
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: bottle
    params:
      body_radius: 0.03182177012392873
      height: 0.18348933568819353
      neck_radius: 0.01258194704787239
      neck_height: 0.01816527635528529
      shoulder_fraction: 0.25572513109603545
      mass: 0.5055715616377621
    seed:
    - 0
    - 0
    - 0
    mass_properties: visual mesh
- name: bottle_01
  category: bottle
  visual_mesh: assets/bottle_01/visual.obj
  collision_file: assets/bottle_01/collision.npz
  mass: 0.30140913967055943
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - 1.0842021724855044e-18
  - 1.0842021724855044e-18
  - 0.08180964430396251
  inertia:
  - 0.0007602739213111175
  - 0.0007602739213111175
  - 0.00013351772102835382
  - 5.2468026759397595e-22
  - -3.9351020069548196e-22
  - 7.870204013909639e-22
  scale: 1.0
  metadata:
    bbox_min:
    - -0.030695432912870007
    - -0.030695432912870007
    - 0.0
    bbox_max:
    - 0.030695432912870007
    - 0.030695432912870007
    - 0.18955208191677309
    critical_dimension: 0.06109525202695858
    volume: 0.00047518424492134825
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: bottle
    params:
      body_radius: 0.030695432912870007
      height: 0.18955208191677309
      neck_radius: 0.013653937570642299
      neck_height: 0.020894989744777333
      shoulder_fraction: 0.17116811245527605
      mass: 0.30140913967055943
    seed:
    - 0
    - 0
    - 1
    mass_properties: visual mesh
- name: bottle_02
  category: bottle
  visual_mesh: assets/bottle_02/visual.obj
  collision_file: assets/bottle_02/collision.npz
  mass: 0.30863979971741207
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -1.734723475976807e-18
  - 6.505213034913027e-19
  - 0.0786824773469649
  inertia:
  - 0.0007512746283257084
  - 0.0007512746283257084
  - 0.00014288614952672835
  - 5.930460431949217e-22
  - -1.5814561151864577e-21
  - 1.5814561151864577e-21
  scale: 1.0
  metadata:
    bbox_min:
    - -0.03173525764498171
    - -0.03173525764498171
    - 0.0
    bbox_max:
    - 0.03173525764498171
    - 0.03173525764498171
    - 0.1913648720917838
    critical_dimension: 0.06316488741058572
    volume: 0.00048430213675273325
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: bottle
    params:
      body_radius: 0.03173525764498171
      height: 0.1913648720917838
      neck_radius: 0.013919122799108936
      neck_height: 0.026838252321608733
      shoulder_fraction: 0.23598710281987584
      mass: 0.30863979971741207
    seed:
    - 0
    - 0
    - 2
    mass_properties: visual mesh
- name: bottle_03
  category: bottle
  visual_mesh: assets/bottle_03/visual.obj
  collision_file: assets/bottle_03/collision.npz
  mass: 0.4812193235416331
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -8.673617379884035e-19
  - -1.5178830414797062e-18
  - 0.0787936888227027
  inertia:
  - 0.0011702651460751095
  - 0.0011702651460751095
  - 0.0002369757597259958
  - -3.2977303914402827e-21
  - -4.655619376150987e-21
  - 2.3278096880754936e-21
  scale: 1.0
  metadata:
    bbox_min:
    - -0.032587028126779584
    - -0.032587028126779584
    - 0.0
    bbox_max:
    - 0.032587028126779584
    - 0.032587028126779584
    - 0.1921245617366955
    critical_dimension: 0.06486022535881665
    volume: 0.0005129997914244598
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: bottle
    params:
      body_radius: 0.032587028126779584
      height: 0.1921245617366955
      neck_radius: 0.013318629773493209
      neck_height: 0.027665735412467817
      shoulder_fraction: 0.20643713974815187
      mass: 0.4812193235416331
    seed:
    - 0
    - 0
    - 3
    mass_properties: visual mesh
- name: can_00
  category: can
  visual_mesh: assets/can_00/visual.obj
  collision_file: assets/can_00/collision.npz
  mass: 0.4503178304121902
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -1.0842021724855044e-18
  - -2.6008821720649155e-18
  - 0.06839267688273348
  inertia:
  - 0.0008150787164932498
  - 0.0008150787164932498
  - 0.00024395300916358467
  - -1.73712124043018e-21
  - 9.23155093138789e-21
  - -6.83394360253989e-21
  scale: 1.0
  metadata:
    bbox_min:
    - -0.03311791033022508
    - -0.03311791033022508
    - 0.0
    bbox_max:
    - 0.03311791033022508
    - 0.03311791033022508
    - 0.13678535376546697
    critical_dimension: 0.06591687707987873
    volume: 0.00046512192334725145
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: can
    params:
      radius: 0.03311791033022508
      height: 0.13678535376546697
      mass: 0.4503178304121902
    seed:
    - 0
    - 1
    - 0
    mass_properties: visual mesh
- name: can_01
  category: can
  visual_mesh: assets/can_01/visual.obj
  collision_file: assets/can_01/collision.npz
  mass: 0.24951923287251812
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -1.0842021724855044e-18
  - 0.0
  - 0.057034668530840535
  inertia:
  - 0.0003325625083529328
  - 0.0003325625083529328
  - 0.00013234128886689277
  - 2.0295237098824428e-21
  - 4.465707514015071e-21
  - 2.3194556684370772e-21
  scale: 1.0
  metadata:
    bbox_min:
    - -0.032789200346310186
    - -0.032789200346310186
    - 0.0
    bbox_max:
    - 0.032789200346310186
    - 0.032789200346310186
    - 0.11406933706168107
    critical_dimension: 0.0652626227688852
    volume: 0.00037967063798036166
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: can
    params:
      radius: 0.032789200346310186
      height: 0.11406933706168107
      mass: 0.24951923287251812
    seed:
    - 0
    - 1
    - 1
    mass_properties: visual mesh
- name: can_02
  category: can
  visual_mesh: assets/can_02/visual.obj
  collision_file: assets/can_02/collision.npz
  mass: 0.4748626253367799
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -1.0842021724855044e-18
  - 6.086328974045648e-19
  - 0.058344123019719404
  inertia:
  - 0.0006587518376275407
  - 0.0006587518376275409
  - 0.00025599069857931613
  - 7.312222853070768e-21
  - 3.507820049768333e-21
  - -1.943198895714227e-36
  scale: 1.0
  metadata:
    bbox_min:
    - -0.03305362830786986
    - -0.03305362830786986
    - 0.0
    bbox_max:
    - 0.03305362830786986
    - 0.03305362830786986
    - 0.11668824603943881
    critical_dimension: 0.06578893210618371
    volume: 0.0003947747883892991
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: can
    params:
      radius: 0.03305362830786986
      height: 0.11668824603943881
      mass: 0.4748626253367799
    seed:
    - 0
    - 1
    - 2
    mass_properties: visual mesh
- name: can_03
  category: can
  visual_mesh: assets/can_03/visual.obj
  collision_file: assets/can_03/collision.npz
  mass: 0.23303735513135176
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -8.673617379884035e-19
  - 0.0
  - 0.072429500590252
  inertia:
  - 0.00046571036034164095
  - 0.00046571036034164106
  - 0.00012632896501642098
  - 4.171265913159185e-22
  - 3.5929967219334986e-21
  - 3.337012730527348e-21
  scale: 1.0
  metadata:
    bbox_min:
    - -0.033123568721343845
    - -0.033123568721343845
    - 0.0
    bbox_max:
    - 0.033123568721343845
    - 0.033123568721343845
    - 0.144859001180504
    critical_dimension: 0.0659281393687166
    volume: 0.0004929316869034498
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: can
    params:
      radius: 0.033123568721343845
      height: 0.144859001180504
      mass: 0.23303735513135176
    seed:
    - 0
    - 1
    - 3
    mass_properties: visual mesh
- name: mug_00
  category: mug
  visual_mesh: assets/mug_00/visual.obj
  collision_file: assets/mug_00/collision.npz
  mass: 0.2255106333332701
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -0.010291348759243566
  - 8.173947629863676e-13
  - 0.03959920939074253
  inertia:
  - 0.0003160263425391961
  - 0.00034462490394326006
  - 0.00027768080065154423
  - -6.546989196930964e-15
  - -6.494867375417703e-06
  - -3.2704127538663306e-12
  scale: 1.0
  metadata:
    bbox_min:
    - -0.05126391723752022
    - -0.03848494589328766
    - 0.0
    bbox_max:
    - 0.05126391723752022
    - 0.03848494589328766
    - 0.09304875880479813
    critical_dimension: 0.07659925823135652
    volume: 0.00013768774057755279
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: mug
    params:
      radius: 0.03848494423503913
      height: 0.09304875583987174
      wall: 0.005202578412475532
      bottom: 0.00658040094086191
      handle_reach: 0.022922549632258978
      handle_span: 0.05490408051310415
      handle_radius: 0.005236683370525488
      mass: 0.2255106333332701
    seed:
    - 0
    - 2
    - 0
    mass_properties: visual mesh
- name: mug_01
  category: mug
  visual_mesh: assets/mug_01/visual.obj
  collision_file: assets/mug_01/collision.npz
  mass: 0.36328171491420236
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -0.010107001613273181
  - 8.192144879126673e-13
  - 0.04418133430624398
  inertia:
  - 0.000590072988743044
  - 0.0006622057883277632
  - 0.0005243347163711959
  - -1.3788188246263903e-14
  - -1.588821372242272e-05
  - -9.035342184448129e-12
  scale: 1.0
  metadata:
    bbox_min:
    - -0.054952725768089294
    - -0.0411139577627182
    - 0.0
    bbox_max:
    - 0.054952725768089294
    - 0.0411139577627182
    - 0.10163827240467072
    critical_dimension: 0.08183196632393426
    volume: 0.00017520769999560104
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: mug
    params:
      radius: 0.04111395962345547
      height: 0.10163827422224955
      wall: 0.005677601576618917
      bottom: 0.006557888711247118
      handle_reach: 0.023904292099588404
      handle_span: 0.06469347566406103
      handle_radius: 0.006612039489424909
      mass: 0.36328171491420236
    seed:
    - 0
    - 2
    - 1
    mass_properties: visual mesh
- name: mug_02
  category: mug
  visual_mesh: assets/mug_02/visual.obj
  collision_file: assets/mug_02/collision.npz
  mass: 0.18224689447050482
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -0.010983245535758765
  - -3.442697515954052e-13
  - 0.0338975699259123
  inertia:
  - 0.00023205278419490626
  - 0.0002650895586660281
  - 0.00022273965219375642
  - 3.04306604614918e-15
  - -8.64790693704142e-06
  - -3.865420393597273e-12
  scale: 1.0
  metadata:
    bbox_min:
    - -0.05276368744671345
    - -0.038310762494802475
    - 0.0
    bbox_max:
    - 0.05276368744671345
    - 0.038310762494802475
    - 0.08649753779172897
    critical_dimension: 0.07625257292929491
    volume: 0.0001229061936108281
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: mug
    params:
      radius: 0.038310764339514365
      height: 0.0864975409279405
      wall: 0.004346923295063474
      bottom: 0.008415123144637777
      handle_reach: 0.02571834955980435
      handle_span: 0.06193075272634974
      handle_radius: 0.0053609593457763635
      mass: 0.18224689447050482
    seed:
    - 0
    - 2
    - 2
    mass_properties: visual mesh
- name: mug_03
  category: mug
  visual_mesh: assets/mug_03/visual.obj
  collision_file: assets/mug_03/collision.npz
  mass: 0.22272377452800218
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -0.009266079018742143
  - 5.147443235542504e-12
  - 0.036720869459157715
  inertia:
  - 0.00032198308986206893
  - 0.0003712007801070509
  - 0.0003177564359582289
  - -4.1275223581873867e-14
  - -1.3216066466122921e-05
  - -9.497866605205166e-12
  scale: 1.0
  metadata:
    bbox_min:
    - -0.0546979159116745
    - -0.041166290640830994
    - 0.0
    bbox_max:
    - 0.0546979159116745
    - 0.041166290640830994
    - 0.09205809980630875
    critical_dimension: 0.0819361249419137
    volume: 0.00014212375444107918
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: mug
    params:
      radius: 0.04116629067702369
      height: 0.09205809798835674
      wall: 0.0044042652453305945
      bottom: 0.0077196307876628185
      handle_reach: 0.022416188093877968
      handle_span: 0.053376050640802745
      handle_radius: 0.006849193640331052
      mass: 0.22272377452800218
    seed:
    - 0
    - 2
    - 3
    mass_properties: visual mesh
- name: cup_00
  category: cup
  visual_mesh: assets/cup_00/visual.obj
  collision_file: assets/cup_00/collision.npz
  mass: 0.27212249423839263
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -8.239936510889834e-18
  - 3.686287386450715e-18
  - 0.04074476740765834
  inertia:
  - 0.0004914109393051572
  - 0.0004914109393051572
  - 0.00033603789292876594
  - 1.082527584856375e-20
  - 3.5723410300260376e-20
  - 7.577693093994625e-21
  scale: 1.0
  metadata:
    bbox_min:
    - -0.04305475466710855
    - -0.04305475466710855
    - 0.0
    bbox_max:
    - 0.04305475466710855
    - 0.04305475466710855
    - 0.10606874111687567
    critical_dimension: 0.08554798643363634
    volume: 0.00010396707419859231
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: cup
    params:
      top_radius: 0.04305475466710855
      bottom_ratio: 0.8548745986194888
      height: 0.10606874111687567
      wall: 0.002975311912799018
      bottom: 0.007794804045902681
      mass: 0.27212249423839263
    seed:
    - 0
    - 3
    - 0
    mass_properties: visual mesh
- name: cup_01
  category: cup
  visual_mesh: assets/cup_01/visual.obj
  collision_file: assets/cup_01/collision.npz
  mass: 0.225195373458362
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -1.3010426069826053e-18
  - 6.071532165918825e-18
  - 0.04193381261803404
  inertia:
  - 0.00031374212101617163
  - 0.00031374212101617174
  - 0.00019168433626985567
  - 4.508796048418012e-21
  - 2.7052776290508075e-21
  - -2.6752189887280207e-20
  scale: 1.0
  metadata:
    bbox_min:
    - -0.035293993338306795
    - -0.035293993338306795
    - 0.0
    bbox_max:
    - 0.035293993338306795
    - 0.035293993338306795
    - 0.09728550495739914
    critical_dimension: 0.07013843202875338
    volume: 7.746410223526615e-05
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: cup
    params:
      top_radius: 0.035293993338306795
      bottom_ratio: 0.8450602265020403
      height: 0.09728550495739914
      wall: 0.00341810944296908
      bottom: 0.006085585444494743
      mass: 0.225195373458362
    seed:
    - 0
    - 3
    - 1
    mass_properties: visual mesh
- name: cup_02
  category: cup
  visual_mesh: assets/cup_02/visual.obj
  collision_file: assets/cup_02/collision.npz
  mass: 0.11800868526041439
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - 5.854691731421724e-18
  - -5.637851296924623e-18
  - 0.05752623188457524
  inertia:
  - 0.00029203490477170866
  - 0.0002920349047717087
  - 0.00013379224956622674
  - -8.663410637884934e-21
  - -6.930728510307947e-21
  - 2.8538293865973896e-20
  scale: 1.0
  metadata:
    bbox_min:
    - -0.04338264465257888
    - -0.04338264465257888
    - 0.0
    bbox_max:
    - 0.04338264465257888
    - 0.04338264465257888
    - 0.1347037119367398
    critical_dimension: 0.08602160900730908
    volume: 0.00011971659538076082
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: cup
    params:
      top_radius: 0.04338264465257888
      bottom_ratio: 0.7281608653718994
      height: 0.1347037119367398
      wall: 0.0031565539534112765
      bottom: 0.009394862383467293
      mass: 0.11800868526041439
    seed:
    - 0
    - 3
    - 2
    mass_properties: visual mesh
- name: cup_03
  category: cup
  visual_mesh: assets/cup_03/visual.obj
  collision_file: assets/cup_03/collision.npz
  mass: 0.16839772688339844
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - 1.3010426069826053e-18
  - 2.3852447794681098e-18
  - 0.043944334883664414
  inertia:
  - 0.00022140182682288436
  - 0.00022140182682288436
  - 0.00012997571024751597
  - 1.4338421280419901e-21
  - -3.555928477544135e-21
  - 1.6747276055530444e-20
  scale: 1.0
  metadata:
    bbox_min:
    - -0.03526563647305387
    - -0.03526563647305387
    - 0.0
    bbox_max:
    - 0.03526563647305387
    - 0.03526563647305387
    - 0.09623970763986757
    critical_dimension: 0.06989622872196193
    volume: 7.589711464290764e-05
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: cup
    params:
      top_radius: 0.03526563647305387
      bottom_ratio: 0.7476152910426832
      height: 0.09623970763986757
      wall: 0.0037522519070140254
      bottom: 0.006501921456064123
      mass: 0.16839772688339844
    seed:
    - 0
    - 3
    - 3
    mass_properties: visual mesh
- name: bowl_00
  category: bowl
  visual_mesh: assets/bowl_00/visual.obj
  collision_file: assets/bowl_00/collision.npz
  mass: 0.1970918008592043
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -3.469446951953614e-18
  - 2.168404344971009e-18
  - 0.023755576857395003
  inertia:
  - 0.00034319278020362233
  - 0.00034319278020362233
  - 0.000573740228932835
  - 2.050601330616381e-21
  - 4.4429695496688254e-21
  - 4.955619882322921e-21
  scale: 1.0
  metadata:
    bbox_min:
    - -0.0730122229053314
    - -0.0730122229053314
    - 0.0
    bbox_max:
    - 0.0730122229053314
    - 0.0730122229053314
    - 0.05321293191426993
    critical_dimension: 0.05321293191426992
    volume: 0.00011925564037956468
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: bowl
    params:
      top_radius: 0.0730122229053314
      foot_ratio: 0.48428890076918724
      height: 0.05321293191426993
      wall: 0.004893386561240295
      bottom: 0.007313846924148453
      mass: 0.1970918008592043
    seed:
    - 0
    - 4
    - 0
    mass_properties: visual mesh
- name: bowl_01
  category: bowl
  visual_mesh: assets/bowl_01/visual.obj
  collision_file: assets/bowl_01/collision.npz
  mass: 0.28737674284348824
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -6.071532165918825e-18
  - 2.168404344971009e-18
  - 0.027918996833706185
  inertia:
  - 0.0005641461279650402
  - 0.0005641461279650402
  - 0.0009052047904837964
  - -2.4303567028920137e-20
  - 1.553834613324402e-20
  - -1.2749412211892531e-20
  scale: 1.0
  metadata:
    bbox_min:
    - -0.07497010676917928
    - -0.07497010676917928
    - 0.0
    bbox_max:
    - 0.07497010676917928
    - 0.07497010676917928
    - 0.06194287596888176
    critical_dimension: 0.061942875968881754
    volume: 0.0001491597988851813
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: bowl
    params:
      top_radius: 0.07497010676917928
      foot_ratio: 0.5055529565836299
      height: 0.06194287596888176
      wall: 0.005185087946156364
      bottom: 0.007663055700253452
      mass: 0.28737674284348824
    seed:
    - 0
    - 4
    - 1
    mass_properties: visual mesh
- name: bowl_02
  category: bowl
  visual_mesh: assets/bowl_02/visual.obj
  collision_file: assets/bowl_02/collision.npz
  mass: 0.3441368377943713
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - 3.0357660829594124e-18
  - -1.734723475976807e-18
  - 0.024627100594358995
  inertia:
  - 0.0005623591508831577
  - 0.0005623591508831577
  - 0.0008999551963568887
  - -4.578031501239331e-20
  - -1.3734094503717993e-20
  - 1.2716754170109253e-20
  scale: 1.0
  metadata:
    bbox_min:
    - -0.06774089821532388
    - -0.06774089821532388
    - 0.0
    bbox_max:
    - 0.06774089821532388
    - 0.06774089821532388
    - 0.05682483254475875
    critical_dimension: 0.056824832544758744
    volume: 0.00013990564950818558
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: bowl
    params:
      top_radius: 0.06774089821532388
      foot_ratio: 0.5872720090250423
      height: 0.05682483254475875
      wall: 0.005536730241511998
      bottom: 0.0075612230610822735
      mass: 0.3441368377943713
    seed:
    - 0
    - 4
    - 2
    mass_properties: visual mesh
- name: bowl_03
  category: bowl
  visual_mesh: assets/bowl_03/visual.obj
  collision_file: assets/bowl_03/collision.npz
  mass: 0.1648489076088885
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - 8.673617379884035e-19
  - 0.0
  - 0.027461789735472777
  inertia:
  - 0.0002596020209192908
  - 0.0002596020209192908
  - 0.00039852993838043104
  - -3.814264915511241e-21
  - -3.559980587810491e-21
  - 1.271421638503747e-20
  scale: 1.0
  metadata:
    bbox_min:
    - -0.0645478944465204
    - -0.0645478944465204
    - 0.0
    bbox_max:
    - 0.0645478944465204
    - 0.0645478944465204
    - 0.06049357093714125
    critical_dimension: 0.06049357093714124
    volume: 0.00013406235217835644
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: bowl
    params:
      top_radius: 0.0645478944465204
      foot_ratio: 0.5655594855788743
      height: 0.06049357093714125
      wall: 0.005579332259041076
      bottom: 0.007313305916422774
      mass: 0.1648489076088885
    seed:
    - 0
    - 4
    - 3
    mass_properties: visual mesh
- name: box_00
  category: box
  visual_mesh: assets/box_00/visual.obj
  collision_file: assets/box_00/collision.npz
  mass: 0.24862839951978755
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - 0.0
  - 0.0
  - 0.05762909758172101
  inertia:
  - 0.00045391981863168946
  - 0.0003120317468925931
  - 0.00021546957753178575
  - -0.0
  - -0.0
  - -0.0
  scale: 1.0
  metadata:
    bbox_min:
    - -0.02106951787401537
    - -0.046432471805007494
    - 0.0
    bbox_max:
    - 0.02106951787401537
    - 0.046432471805007494
    - 0.11525819516344202
    critical_dimension: 0.04213903574803074
    volume: 0.0004510328849592333
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: box
    params:
      size_x: 0.04213903574803074
      size_y: 0.09286494361001499
      size_z: 0.11525819516344202
      mass: 0.24862839951978755
    seed:
    - 0
    - 5
    - 0
    mass_properties: visual mesh
- name: box_01
  category: box
  visual_mesh: assets/box_01/visual.obj
  collision_file: assets/box_01/collision.npz
  mass: 0.5183133605427074
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - 0.0
  - 0.0
  - 0.049390304308903545
  inertia:
  - 0.0010112131368517844
  - 0.000496983379291849
  - 0.0006652800287284527
  - -0.0
  - -0.0
  - -0.0
  scale: 1.0
  metadata:
    bbox_min:
    - -0.020907888831997307
    - -0.05842519921633847
    - 0.0
    bbox_max:
    - 0.020907888831997307
    - 0.05842519921633847
    - 0.09878060861780709
    critical_dimension: 0.04181577766399461
    volume: 0.00048266084976082593
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: box
    params:
      size_x: 0.041815777663994615
      size_y: 0.11685039843267694
      size_z: 0.09878060861780709
      mass: 0.5183133605427074
    seed:
    - 0
    - 5
    - 1
    mass_properties: visual mesh
- name: box_02
  category: box
  visual_mesh: assets/box_02/visual.obj
  collision_file: assets/box_02/collision.npz
  mass: 0.39302208451739484
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - 0.0
  - 0.0
  - 0.037550919214452035
  inertia:
  - 0.00043780149439022204
  - 0.00022396591180850578
  - 0.00029230790383040354
  - -0.0
  - -0.0
  - -0.0
  scale: 1.0
  metadata:
    bbox_min:
    - -0.017305948296532044
    - -0.043951528012265574
    - 0.0
    bbox_max:
    - 0.017305948296532044
    - 0.043951528012265574
    - 0.07510183842890407
    critical_dimension: 0.03461189659306408
    volume: 0.00022849670395297492
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: box
    params:
      size_x: 0.03461189659306409
      size_y: 0.08790305602453115
      size_z: 0.07510183842890407
      mass: 0.39302208451739484
    seed:
    - 0
    - 5
    - 2
    mass_properties: visual mesh
- name: box_03
  category: box
  visual_mesh: assets/box_03/visual.obj
  collision_file: assets/box_03/collision.npz
  mass: 0.31934597472087417
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - 0.0
  - 0.0
  - 0.055668253174444085
  inertia:
  - 0.0005723345471618023
  - 0.00035724171200168494
  - 0.00026981718106075005
  - -0.0
  - -0.0
  - -0.0
  scale: 1.0
  metadata:
    bbox_min:
    - -0.01603264572438418
    - -0.047724950191773946
    - 0.0
    bbox_max:
    - 0.01603264572438418
    - 0.047724950191773946
    - 0.11133650634888817
    critical_dimension: 0.03206529144876836
    volume: 0.0003407597261234131
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: box
    params:
      size_x: 0.03206529144876836
      size_y: 0.09544990038354789
      size_z: 0.11133650634888817
      mass: 0.31934597472087417
    seed:
    - 0
    - 5
    - 3
    mass_properties: visual mesh
- name: ball_00
  category: ball
  visual_mesh: assets/ball_00/visual.obj
  collision_file: assets/ball_00/collision.npz
  mass: 0.07592779532774067
  friction:
  - 0.8
  - 0.005
  - 0.001
  com:
  - 6.505213034913027e-19
  - -2.168404344971009e-18
  - 0.03171440103504045
  inertia:
  - 3.0371949565911386e-05
  - 3.0371949565911393e-05
  - 3.0371949565911393e-05
  - -2.0743155665258565e-22
  - -3.704134940224744e-22
  - 5.333954313923631e-22
  scale: 1.0
  metadata:
    bbox_min:
    - -0.03171440103504045
    - -0.03171440103504045
    - 0.0
    bbox_max:
    - 0.03171440103504045
    - 0.03171440103504045
    - 0.0634288020700809
    critical_dimension: 0.06314157313728018
    volume: 0.0001324659832493988
  contact:
    condim: 6
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: ball
    params:
      radius: 0.03171440103504045
      mass: 0.07592779532774067
    seed:
    - 0
    - 6
    - 0
    mass_properties: visual mesh
- name: ball_01
  category: ball
  visual_mesh: assets/ball_01/visual.obj
  collision_file: assets/ball_01/collision.npz
  mass: 0.14423309251764138
  friction:
  - 0.8
  - 0.005
  - 0.001
  com:
  - 4.336808689942018e-19
  - 1.0842021724855044e-19
  - 0.04282654833490922
  inertia:
  - 0.00010520827862894067
  - 0.00010520827862894068
  - 0.00010520827862894065
  - -9.143894879255734e-22
  - 5.029142183590654e-22
  - 9.143894879255734e-22
  scale: 1.0
  metadata:
    bbox_min:
    - -0.04282654833490922
    - -0.04282654833490922
    - 0.0
    bbox_max:
    - 0.04282654833490922
    - 0.04282654833490922
    - 0.08565309666981843
    critical_dimension: 0.08526522796120925
    volume: 0.0003261925563301945
  contact:
    condim: 6
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: ball
    params:
      radius: 0.04282654833490922
      mass: 0.14423309251764138
    seed:
    - 0
    - 6
    - 1
    mass_properties: visual mesh
- name: ball_02
  category: ball
  visual_mesh: assets/ball_02/visual.obj
  collision_file: assets/ball_02/collision.npz
  mass: 0.09869684548267091
  friction:
  - 0.8
  - 0.005
  - 0.001
  com:
  - 4.336808689942018e-19
  - -1.0299920638612292e-18
  - 0.025424545267370893
  inertia:
  - 2.5372806842972626e-05
  - 2.537280684297262e-05
  - 2.5372806842972626e-05
  - -1.6821772131992026e-22
  - -2.9905372679096936e-22
  - 8.410886065996013e-23
  scale: 1.0
  metadata:
    bbox_min:
    - -0.025424545267370893
    - -0.025424545267370893
    - 0.0
    bbox_max:
    - 0.025424545267370893
    - 0.025424545267370893
    - 0.050849090534741785
    critical_dimension: 0.05061882716019399
    volume: 6.824870398661804e-05
  contact:
    condim: 6
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: ball
    params:
      radius: 0.025424545267370893
      mass: 0.09869684548267091
    seed:
    - 0
    - 6
    - 2
    mass_properties: visual mesh
- name: ball_03
  category: ball
  visual_mesh: assets/ball_03/visual.obj
  collision_file: assets/ball_03/collision.npz
  mass: 0.14401168131822073
  friction:
  - 0.8
  - 0.005
  - 0.001
  com:
  - -6.505213034913027e-19
  - 2.168404344971009e-19
  - 0.04586882055218684
  inertia:
  - 0.00012050129658614227
  - 0.00012050129658614229
  - 0.00012050129658614226
  - -5.759068353290013e-22
  - -2.0063851037268433e-21
  - 2.229316781918715e-22
  scale: 1.0
  metadata:
    bbox_min:
    - -0.04586882055218684
    - -0.04586882055218684
    - 0.0
    bbox_max:
    - 0.04586882055218684
    - 0.04586882055218684
    - 0.09173764110437369
    critical_dimension: 0.09132221934182877
    volume: 0.00040076293239403577
  contact:
    condim: 6
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: ball
    params:
      radius: 0.04586882055218684
      mass: 0.14401168131822073
    seed:
    - 0
    - 6
    - 3
    mass_properties: visual mesh
- name: cylinder_00
  category: cylinder
  visual_mesh: assets/cylinder_00/visual.obj
  collision_file: assets/cylinder_00/collision.npz
  mass: 0.05330876811768962
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -2.2333855715402614e-19
  - -7.290067506648533e-21
  - 0.07885637385800401
  inertia:
  - 0.00011209110736577905
  - 0.00011209110736577905
  - 3.187955175382215e-06
  - -3.87561958172635e-23
  - -4.960793064609728e-23
  - -2.247859357401283e-22
  scale: 1.0
  metadata:
    bbox_min:
    - -0.010971526552437902
    - -0.010971526552437902
    - 0.0
    bbox_max:
    - 0.010971526552437902
    - 0.010971526552437902
    - 0.15771274771600802
    critical_dimension: 0.021837391306529324
    volume: 5.9259314511112205e-05
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: cylinder
    params:
      radius: 0.010971526552437902
      height: 0.15771274771600802
      density: 899.5846232357827
    seed:
    - 0
    - 7
    - 0
    mass_properties: visual mesh
- name: cylinder_01
  category: cylinder
  visual_mesh: assets/cylinder_01/visual.obj
  collision_file: assets/cylinder_01/collision.npz
  mass: 0.04560720132297648
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -3.356996817828373e-19
  - 5.524465872846989e-19
  - 0.04000265440841625
  inertia:
  - 2.6562636485490876e-05
  - 2.6562636485490876e-05
  - 4.471134804829686e-06
  - -3.508615680883729e-23
  - 7.6551614855645e-23
  - 2.950426822561316e-23
  scale: 1.0
  metadata:
    bbox_min:
    - -0.014047610255158795
    - -0.014047610255158795
    - 0.0
    bbox_max:
    - 0.014047610255158795
    - 0.014047610255158795
    - 0.0800053088168325
    critical_dimension: 0.027959934344355505
    volume: 4.9280988779019886e-05
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: cylinder
    params:
      radius: 0.014047610255158795
      height: 0.0800053088168325
      density: 925.4522373218407
    seed:
    - 0
    - 7
    - 1
    mass_properties: visual mesh
- name: cylinder_02
  category: cylinder
  visual_mesh: assets/cylinder_02/visual.obj
  collision_file: assets/cylinder_02/collision.npz
  mass: 0.22340901611979433
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -9.938186121771889e-19
  - -4.893716218423636e-19
  - 0.087807928657636
  inertia:
  - 0.0006065344975660254
  - 0.0006065344975660254
  - 6.47120484322805e-05
  - -3.661920771365324e-22
  - 3.0837227548339606e-21
  - 2.977719785136543e-21
  scale: 1.0
  metadata:
    bbox_min:
    - -0.02414640632455132
    - -0.02414640632455132
    - 0.0
    bbox_max:
    - 0.02414640632455132
    - 0.02414640632455132
    - 0.175615857315272
    critical_dimension: 0.048060269556428815
    volume: 0.00031961300717090087
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: cylinder
    params:
      radius: 0.02414640632455132
      height: 0.175615857315272
      density: 698.9985110347367
    seed:
    - 0
    - 7
    - 2
    mass_properties: visual mesh
- name: cylinder_03
  category: cylinder
  visual_mesh: assets/cylinder_03/visual.obj
  collision_file: assets/cylinder_03/collision.npz
  mass: 0.29529606190410895
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -5.889556236802776e-19
  - 6.812597595978907e-20
  - 0.0848904366822384
  inertia:
  - 0.0007839860336696176
  - 0.0007839860336696176
  - 0.0001492937491646874
  - -7.2465115128776765e-22
  - -4.347906907726609e-21
  - 1.222848817798107e-21
  scale: 1.0
  metadata:
    bbox_min:
    - -0.0319008506123623
    - -0.0319008506123623
    - 0.0
    bbox_max:
    - 0.0319008506123623
    - 0.0319008506123623
    - 0.1697808733644768
    critical_dimension: 0.06349447859454871
    volume: 0.0005393230702773564
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: cylinder
    params:
      radius: 0.0319008506123623
      height: 0.1697808733644768
      density: 547.5309293782811
    seed:
    - 0
    - 7
    - 3
    mass_properties: visual mesh
- name: irregular_00
  category: irregular
  visual_mesh: assets/irregular_00/visual.obj
  collision_file: assets/irregular_00/collision.npz
  mass: 0.12817915361509627
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - 0.0012142776626376415
  - 0.0006597854601907796
  - 0.019612214496089415
  inertia:
  - 3.556688159951809e-05
  - 0.00010807837579778951
  - 0.00012155466273264846
  - 6.628432674260723e-06
  - 4.1717314896083416e-07
  - 4.1408908321270885e-07
  scale: 1.0
  metadata:
    bbox_min:
    - -0.055382492020726204
    - -0.03246374800801277
    - 0.0
    bbox_max:
    - 0.055382492020726204
    - 0.03246374800801277
    - 0.04377789422869682
    critical_dimension: 0.04353133495936317
    volume: 0.00015440838656790852
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: irregular
    params:
      lobe_radius: 0.02863561452888717
      lobes: 3.5440363865826834
      density: 830.1307750451969
    seed:
    - 0
    - 8
    - 0
    mass_properties: visual mesh
- name: irregular_01
  category: irregular
  visual_mesh: assets/irregular_01/visual.obj
  collision_file: assets/irregular_01/collision.npz
  mass: 0.10648895526589161
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -0.002223351589988542
  - 0.000871922696500715
  - 0.015340010807629952
  inertia:
  - 2.5116406672940374e-05
  - 7.781361713015179e-05
  - 9.177370225164161e-05
  - -5.195081954224513e-06
  - -7.974285842653039e-07
  - -3.952377620857961e-07
  scale: 1.0
  metadata:
    bbox_min:
    - -0.0538554061204195
    - -0.03341962955892086
    - 0.0
    bbox_max:
    - 0.0538554061204195
    - 0.03341962955892086
    - 0.033727262169122696
    critical_dimension: 0.03362414683120382
    volume: 0.00011265390042885257
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: irregular
    params:
      lobe_radius: 0.026588152818972477
      lobes: 3.7589061140159936
      density: 945.2753509688333
    seed:
    - 0
    - 8
    - 1
    mass_properties: visual mesh
- name: irregular_02
  category: irregular
  visual_mesh: assets/irregular_02/visual.obj
  collision_file: assets/irregular_02/collision.npz
  mass: 0.09288081716722046
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -0.0004549309543699204
  - 0.001153013699331736
  - 0.015010992076033363
  inertia:
  - 1.9129781661033452e-05
  - 5.9096566378422594e-05
  - 6.861718475634339e-05
  - -1.7990134978630571e-06
  - -3.192708075803017e-06
  - 6.136468678444818e-08
  scale: 1.0
  metadata:
    bbox_min:
    - -0.04973288252949715
    - -0.029843234457075596
    - 0.0
    bbox_max:
    - 0.04973288252949715
    - 0.029843234457075596
    - 0.03232934698462486
    critical_dimension: 0.03222785826854651
    volume: 9.298752488719035e-05
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: irregular
    params:
      lobe_radius: 0.025669416850064006
      lobes: 3.579662521282744
      density: 998.8524512282767
    seed:
    - 0
    - 8
    - 2
    mass_properties: visual mesh
- name: irregular_03
  category: irregular
  visual_mesh: assets/irregular_03/visual.obj
  collision_file: assets/irregular_03/collision.npz
  mass: 0.06464576764481492
  friction:
  - 0.8
  - 0.005
  - 0.0001
  com:
  - -0.0014422117254833517
  - 0.0005360441162609545
  - 0.01580010132133859
  inertia:
  - 1.6239029378530904e-05
  - 2.2571771763356e-05
  - 3.1471737125978235e-05
  - 2.396033202609591e-06
  - 1.753640385378847e-06
  - -4.2336822319357336e-07
  scale: 1.0
  metadata:
    bbox_min:
    - -0.03678563889116049
    - -0.03260323219001293
    - 0.0
    bbox_max:
    - 0.03678563889116049
    - 0.03260323219001293
    - 0.03444983810186386
    critical_dimension: 0.03420909648620086
    volume: 7.903204896205868e-05
  contact:
    condim: 4
    solref:
    - 0.005
    - 1.0
    solimp:
    - 0.95
    - 0.99
    - 0.001
    - 0.5
    - 2.0
    margin: 0.0
    gap: 0.0
  source:
    generator: irregular
    params:
      lobe_radius: 0.026791914439754812
      lobes: 2.981960342605324
      density: 817.9690200851271
    seed:
    - 0
    - 8
    - 3
    mass_properties: visual mesh
