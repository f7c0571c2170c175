# pour_drink_robust.yaml: the same task as pour_drink_robust.task, in YAML (written by: skilldsl fmt pour_drink_robust.task --to yaml)
# POUR_DRINK with behaviour-tree fallbacks and retries:
#   - look again after a second (then from the home pose, then from two side poses) when a tag is not seen,
#   - re-grasp, from the home pose and a fresh look, when a grasp missed, the container slipped, or it hangs
#     tilted or off its centre in the fingers (put down where it stood first, until it touches the table),
#   - re-align above the drop box before pouring when the TCP is not where PLACE_TO_ALIGN put it,
#   - and know when it failed: after the pour, look at the box and fail unless the particles are seen in it.
task: pour_drink_robust
params:
  container:
    type: marker
    default: drink
  drop_box:
    type: marker
    default: box
  # goal frames as in pour_drink.task (see there): grasp offset in the container tag's axes, box centre in
  # the box tag's axes, TCP above the box centre in the base axes, TCP pointing down, pour tilt about base x
  grasp_offset:
    type: vector
    default: (0, 0.053, -0.0355)
  box_centre:
    type: vector
    default: (0, 0.102, -0.0605)
  align_above:
    type: vector
    default: (0, 0.05, 0.22)
  down:
    type: vector
    default: (180 deg, 0 deg, 0 deg)
  pour_angle:
    type: number
    default: 115 deg
  attempts:
    type: number
    default: 3
  # the box's inside in its tag's axes, from the floor centre: half along the tag's x (the box's y), half along
  # its y (the box's x), and the rim height plus 1 cm
  box_inside:
    type: vector
    default: (8.5 cm, 6.5 cm, 7 cm)
  # where the camera looks at the box after the pour: the TCP 30 cm above the box floor and 10 cm towards the
  # robot (base axes), so that the box lies in the half of the image the held container does not cover
  view_offset:
    type: vector
    default: (-0.1, 0, 0.3)
  # particles seen in the box for a pour that landed: 24 in the cup, at least 80% (20) must land; the camera
  # sees about 93% of the particles lying in the box (tests/perception/test_pour_perception.py)
  pour_seen:
    type: number
    default: 19
  # the held container may lean this much in the fingers (the judge's PLACE tolerance)
  max_tilt:
    type: number
    default: 10 deg
  # the held container's axis may pass this far from the TCP (caught 6-10 cm off its centre, it pours beside the
  # box; the dev split's centred grasps hang within 3 mm, and up to 5 cm along the pads still pours into the box)
  max_offset:
    type: number
    default: 2 cm
  # the unexpected wrist force that says the container being put down stands on the table, if the TCP is at most
  # this much higher than where it puts the container down (a tilted container touches first, and PLACE's path
  # comes down before it has gone all the way across; a touch higher up is not the table)
  touch_force:
    type: number
    default: 3 N
  touch_height:
    type: number
    default: 4 cm
  # the second observation poses, for tags at the table's sides (|y| >= 0.2 m) that the home pose loses:
  # the home pose's height and orientation, 18 cm to either side
  look_left:
    type: vector
    default: (0.36, 0.18, 0.46)
  look_right:
    type: vector
    default: (0.36, -0.18, 0.46)
  look_turn:
    type: vector
    default: (180 deg, 0 deg, 90 deg)
markers:
  drink: 1
  box: 2
  glass: 3
skills:
  pick:
    path: ../skills/pick
    encoder: dmp
  place:
    path: ../skills/place
    encoder: gmr
  pour:
    path: ../skills/pour
    encoder: gmr
subtrees:
  # SUCCESS once tag m is seen: it is, or looking again after a second finds it (something was in front of
  # the camera), or looking from the home pose does, or from one of the side poses.
  see:
    params:
      m:
        type: marker
    tree:
      fallback: memory
      name: see
      children:
      - condition: marker_visible(m)
      - retry: 3
        child:
          sequence: memory
          name: look again
          children:
          - wait: 1 s
          - look:
            - m
      - sequence: memory
        name: look from home
        children:
        - home: null
        - look:
          - m
      - sequence: memory
        name: look from the left
        children:
        - look_from: pose(look_left, look_turn)
        - look:
          - m
      - sequence: memory
        name: look from the right
        children:
        - look_from: pose(look_right, look_turn)
        - look:
          - m
  # SUCCESS with the object between the fingers: already held, or (re-)grasped: open the gripper, back to
  # the home pose (the observation pose PICK was taught from; after a missed grasp the arm is down by the
  # object), see the object afresh (it may have been moved), pick.
  grasp:
    params:
      obj:
        type: marker
      tries:
        type: number
        default: 3
    tree:
      fallback: memory
      name: hold
      children:
      - condition: holding()
      - retry: tries
        child:
          sequence: memory
          name: grasp
          children:
          - gripper: open
          - home: null
          - subtree: see
            m: obj
          # where it stands: a put-down sets it back there (a held container's tag, seen in the hand,
          # is no longer where it stood)
          - set: stood
            value: pose(obj)
          - skill: pick
            goal: pose(obj).offset(grasp_offset).rotate(z, 90 deg).rotate(x, 180 deg)
          - condition: holding()
  # PLACE_TO_ALIGN, skipped when the TCP already is at the aligned pose above the box centre.
  align:
    params:
      target:
        type: marker
    tree:
      fallback: memory
      name: aligned
      children:
      - condition: near(tcp(), pose(pose(target).offset(box_centre).offset_world(align_above).position, down), 1.5
          cm, 10 deg)
      # the box's pose is remembered from the look at the start (it does not move); looking again from
      # home here would carry the container home and back
      - skill: place
        goal: pose(pose(target).offset(box_centre).offset_world(align_above).position, down)
  # SUCCESS when the held container stands upright and centred in the fingers (its walls seen by the wrist
  # camera); otherwise it is put down where it stood (PLACE to the grasp pose 1 cm up, less how far off its
  # centre it hangs, stopped where it touches the table first: a tilted container reaches lower), let go, and
  # this FAILS, so that the retry around it grasps it again.
  held_well:
    params: {}
    tree:
      fallback: memory
      name: held well
      children:
      - condition: held_tilt() < max_tilt and norm(held_offset()) < max_offset
      - force_failure:
          sequence: memory
          name: put down
          children:
          - set: down
            value: bb.stood.offset(grasp_offset).rotate(z, 90 deg).rotate(x, 180 deg).offset_world(-held_offset()).offset_world(0,
              0, 0.01)
          - fallback: memory
            name: down until it stands
            children:
            - guard: not contact(touch_force)
              child:
                # the guard watches the contact: the skill's own limit is off
                skill: place
                goal: bb.down
                contact: false
            - condition: contact(touch_force) and tcp().z < bb.down.z + touch_height
          - gripper: open
          - home: null
tree:
  sequence: memory
  name: POUR_DRINK robust
  children:
  # the box is seen before anything is held (from a side pose when it stands at the table's edge)
  - subtree: see
    m: drop_box
  - retry: attempts
    child:
      sequence: memory
      name: transfer
      children:
      - subtree: grasp
        obj: container
      - subtree: align
        target: drop_box
      # slipped during the transfer: fail this attempt, the retry re-grasps
      - condition: holding()
      - subtree: held_well
      - subtree: align
        target: drop_box
      - guard: holding()
        child:
          skill: pour
          goal: pose(pose(drop_box).offset(box_centre).offset_world(align_above).position, down).rotate_world(x,
            pour_angle)
  # the pour's result, seen: a failed pour cannot be retried (the container is empty)
  - look_from: pose(pose(drop_box).offset(box_centre).offset_world(view_offset).position, down)
  - condition: particles_in(pose(drop_box).offset(box_centre), box_inside) >= pour_seen
