; Betty's tool use, geometric: the operators and names of the seed's rule set
; (domains/betty-strips), with what is geometric computed by the geometry plugin against a world
; file instead of written as facts. `grabbable` (the empty beak can take X by its handle, without
; collision) and `connectable` (the tip of tool Y, carried, can be brought to X's hook) are
; attached predicates; every operator moves the world through an attached effect, whose outcomes
; are refined poses (docs/geometry.md).
;
; Differences from the rule set, each because geometry decides it:
;   - grabbable and connectable are not fluents that actions set: they hold or not in the world
;     a state carries; connectable names the tool (connectable X Y) where the rule set has
;     connectable X;
;   - boundToolMakeGrabbable X drags X (hooked on a carried tool) until the empty beak could take
;     it; boundObstacleMakeGrabbable X X does the same for an object that is no tool (the rule
;     set's obstacle that makes another object grabbable has no geometric counterpart yet);
;   - boundObstacleMakeConnectable is left out (geometry makes X connectable where it is);
;   - connect X Y needs Y in the beak (grabbed by a base) where the rule set only asks that Y be
;     bound: a crow works with the tool it holds, not with one hanging on another (the plugin's
;     hook and connectable agree). Besides, the heuristics then see that every tool of a chain
;     must be taken in turn (docs/tool-use.md, k-tool chains);
;   - bendTool X Y (Weir et al. 2002, at the end) is new: a tool held in the beak takes its bent
;     form, a hook; a body that needs a hook (a bucket's handle) can only be hooked by one;
;   - turnTool X Y (at the end) is new: a tool held in the beak is turned in it.
; Costs: 100 per step plus the motion in millimetres (the plugin's outcome cost), so plans are
; shortest first, then least motion.
(define (domain betty)
  (:requirements :strips :negative-preconditions :equality :existential-preconditions
                 :action-costs :semantic-attachments)
  (:predicates
    (grabbed ?x ?y)        ; X is held in the beak of (the base) Y
    (connected ?x ?y)      ; X hangs on (is hooked by) tool Y
    (freeToBind ?y)        ; holder Y can take one more object
    (freeToBeBound ?x)     ; X is bound to nothing
    (freeToBeUnbound ?x)   ; X may be released: nothing hangs on it
    (isTool ?x)
    (isBase ?x))
  (:functions (total-cost) - number)
  (:attached-predicates geometry
    (grabbable ?x)
    (connectable ?x ?y))
  (:attached-effects geometry
    (grasp ?x) (release ?x) (hook ?x ?y) (unhook ?x ?y) (bring ?x) (bend ?x) (turn ?x))

  (:action grab
    :parameters (?x ?y)
    :precondition (and (isBase ?y) (grabbable ?x) (freeToBeBound ?x) (freeToBind ?y))
    :effect (and (grabbed ?x ?y) (not (freeToBeBound ?x)) (not (freeToBind ?y))
                 (grasp ?x) (increase (total-cost) 100)))

  (:action letGo
    :parameters (?x ?y)
    :precondition (and (grabbed ?x ?y) (freeToBeUnbound ?x))
    :effect (and (not (grabbed ?x ?y)) (freeToBeBound ?x) (freeToBind ?y)
                 (release ?x) (increase (total-cost) 100)))

  (:action connect
    :parameters (?x ?y)
    :precondition (and (isTool ?y) (not (= ?x ?y)) (exists (?b) (and (isBase ?b) (grabbed ?y ?b)))
                       (freeToBind ?y) (freeToBeBound ?x) (connectable ?x ?y))
    :effect (and (connected ?x ?y) (not (freeToBeBound ?x)) (not (freeToBind ?y))
                 (not (freeToBeUnbound ?y)) (hook ?x ?y) (increase (total-cost) 100)))

  (:action disconnect
    :parameters (?x ?y)
    :precondition (and (connected ?x ?y) (freeToBeUnbound ?x))
    :effect (and (not (connected ?x ?y)) (freeToBeBound ?x) (freeToBind ?y)
                 (freeToBeUnbound ?y) (unhook ?x ?y) (increase (total-cost) 100)))

  (:action boundToolMakeGrabbable
    :parameters (?x)
    :precondition (and (isTool ?x) (exists (?y) (connected ?x ?y)))
    :effect (and (bring ?x) (increase (total-cost) 100)))

  (:action boundObstacleMakeGrabbable
    :parameters (?x ?y)
    :precondition (and (= ?x ?y) (not (isTool ?x)) (not (isBase ?x))
                       (exists (?z) (connected ?x ?z)))
    :effect (and (bring ?x) (increase (total-cost) 100)))

  ; Not in the seed's rule set: after Weir et al. 2002, a tool held in the beak is bent into a
  ; hook (the world file gives the tools that bend their bent form; others have no outcome).
  (:action bendTool
    :parameters (?x ?y)
    :precondition (and (isTool ?x) (isBase ?y) (grabbed ?x ?y) (freeToBind ?x))
    :effect (and (bend ?x) (increase (total-cost) 100)))

  ; Not in the seed's rule set either: a tool held in the beak is turned in it, as a crow re-grips
  ; a stick: along the bill, or half a radian below or above it (a tool taken from the table lies
  ; as it lay, at the beak's pitch against the bill; pointing it down a tube needs it along the
  ; bill). Nothing may hang on it.
  (:action turnTool
    :parameters (?x ?y)
    :precondition (and (isTool ?x) (isBase ?y) (grabbed ?x ?y) (freeToBind ?x))
    :effect (and (turn ?x) (increase (total-cost) 100))))
